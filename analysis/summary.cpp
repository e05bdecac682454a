#include "analysis/summary.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

#include "granwave_version.h"

namespace granwave::analysis {

using Json = nlohmann::ordered_json;

namespace {

/// Suffix of a fit parameter's unit in summary.json.
std::string param_key(const std::string& name) {
  if (name == "D" || name == "w") return name + "_l";
  return name;  // c [1], amplitude [1] (a fraction of f)
}

Json fit_json(const FitResult& r) {
  Json j = Json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    j[param_key(r.names[i])] = r.params[i];
    j[param_key(r.names[i]) + "_error"] = r.std_errors[i];
  }
  j["amplitude_used"] = r.amplitude;
  j["reduced_chi2"] = r.reduced_chi2;
  j["chi2"] = r.chi2;
  j["rms"] = r.rms;
  j["dof"] = r.dof;
  j["converged"] = r.converged;
  return j;
}

Json comparison_json(const TheoryComparison& c) {
  Json j = Json::object();
  j["best"] = to_string(c.best);
  Json joint = Json::object();
  joint["elastic"] = fit_json(c.elastic);
  joint["parabolic"] = fit_json(c.parabolic);
  joint["hyperbolic"] = fit_json(c.hyperbolic);
  j["joint"] = joint;
  Json y = Json::array(), best = Json::array(), ce = Json::array(), cp = Json::array(), ch = Json::array();
  std::map<std::string, long> counts{{"elastic", 0}, {"parabolic", 0}, {"hyperbolic", 0}};
  for (const auto& h : c.heights) {
    y.push_back(h.y);
    best.push_back(to_string(h.best));
    ++counts[to_string(h.best)];
    ce.push_back(h.elastic.reduced_chi2);
    cp.push_back(h.parabolic.reduced_chi2);
    ch.push_back(h.hyperbolic.reduced_chi2);
  }
  Json per = Json::object();
  per["y_l"] = y;
  per["best"] = best;
  per["reduced_chi2_elastic"] = ce;
  per["reduced_chi2_parabolic"] = cp;
  per["reduced_chi2_hyperbolic"] = ch;
  j["per_row"] = per;
  Json cnt = Json::object();
  for (const auto& [k, v] : counts) cnt[k] = v;
  j["best_counts"] = cnt;
  return j;
}

void slope_json(const WidthSlope& s, const std::string& prefix, Json& j) {
  j[prefix] = s.slope_origin;
  j[prefix + "_error"] = s.slope_origin_error;
  j[prefix + "_affine"] = s.slope;
  j[prefix + "_affine_error"] = s.slope_error;
  j[prefix + "_intercept_l"] = s.intercept;
  j[prefix + "_points"] = s.n;
}

Json estimate_json(const Estimate& e) {
  Json j = Json::object();
  j["value"] = e.value;
  j["error"] = e.error;
  j["plain"] = e.plain;
  j["bias"] = e.bias;
  j["realizations"] = e.realizations;
  return j;
}

Json estimates_json(const StaticEstimates& e) {
  Json j = Json::object();
  j["method"] = e.method;
  j["realizations"] = e.realizations;
  j["width_slope_below"] = estimate_json(e.width_slope_below);
  j["width_slope_above"] = estimate_json(e.width_slope_above);
  Json conv = Json::array();
  for (const ConvergencePoint& p : e.width_convergence) conv.push_back(estimate_json(p.estimate));
  j["width_slope_below_convergence"] = conv;
  j["settled"] = e.settled;
  Json rows = Json::object(), y = Json::array(), w = Json::array(), we = Json::array(), pk = Json::array(), pe = Json::array();
  for (std::size_t r = 0; r < e.row_y.size(); ++r) {
    y.push_back(e.row_y[r]);
    w.push_back(e.row_width[r].value);
    we.push_back(e.row_width[r].error);
    pk.push_back(e.row_peak[r].value);
    pe.push_back(e.row_peak[r].error);
  }
  rows["y_l"] = y;
  rows["width_l"] = w;
  rows["width_error_l"] = we;
  rows["peak"] = pk;
  rows["peak_error"] = pe;
  j["rows"] = rows;
  Json mis = Json::object();
  for (std::size_t r = 0; r < e.references.size(); ++r) {
    Json m = Json::object();
    m["xx"] = estimate_json(e.misfit_xx[r]);
    m["yy"] = estimate_json(e.misfit_yy[r]);
    m["xy"] = estimate_json(e.misfit_xy[r]);
    mis[e.references[r]] = m;
  }
  j["misfit"] = mis;
  Json sym = Json::object();
  sym["xx"] = estimate_json(e.symmetry_xx);
  sym["yy"] = estimate_json(e.symmetry_yy);
  sym["xy"] = estimate_json(e.symmetry_xy);
  j["symmetry"] = sym;
  j["wall_shear"] = estimate_json(e.wall_shear);
  j["wall_row_y_l"] = e.wall_row_y;
  return j;
}

Json stats_json(const ScalarStats& s) {
  Json j = Json::object();
  j["mean"] = s.mean;
  j["std_dev"] = s.std_dev;
  j["std_error"] = s.std_error;
  j["n"] = s.n;
  return j;
}

/// summary.json's `statics`: the rows, widths, peaks, slopes and symmetry of the field analysed.
Json statics_json(const StaticAnalysis& s) {
  Json st = Json::object();
  Json y = Json::array(), wd = Json::array(), fw = Json::array(), pk = Json::array(), yy0 = Json::array(),
       area = Json::array();
  for (const RowProfile& r : s.rows) {
    y.push_back(r.y);
    wd.push_back(r.fwhm.width);
    fw.push_back(r.width.width);
    pk.push_back(r.peaks);
    yy0.push_back(r.width.peak * (r.y > 0 ? -1.0 : 1.0));
    double sum = 0;
    for (std::size_t j = 0; j + 1 < s.x.size(); ++j) sum += 0.5 * (r.yy[j] + r.yy[j + 1]) * (s.x[j + 1] - s.x[j]);
    area.push_back(sum);
  }
  st["rows_y_l"] = y;
  st["width_l"] = fw;
  st["fwhm_l"] = wd;
  st["peaks"] = pk;
  st["peak_sigma_yy"] = yy0;
  st["force_fraction"] = area;
  slope_json(s.slope_below, "width_slope_below", st);
  slope_json(s.slope_above, "width_slope_above", st);
  st["single_peak"] = s.single_peak;
  Json sym = Json::object();
  Json sd = Json::array(), sx = Json::array(), sy = Json::array(), sxy = Json::array();
  for (const SymmetryAt& m : s.symmetry) sd.push_back(m.distance), sx.push_back(m.xx), sy.push_back(m.yy), sxy.push_back(m.xy);
  sym["distance_l"] = sd;
  sym["xx"] = sx;
  sym["yy"] = sy;
  sym["xy"] = sxy;
  sym["mean_xx"] = s.symmetry_xx.mean;
  sym["mean_yy"] = s.symmetry_yy.mean;
  sym["mean_xy"] = s.symmetry_xy.mean;
  st["symmetry"] = sym;
  Json snotes = Json::array();
  for (const auto& n : s.notes) snotes.push_back(n);
  st["notes"] = snotes;
  return st;
}

}  // namespace

Json branch_json(const Branch& b) {
  Json j = Json::object();
  Json pts = Json::array();
  for (const BranchPoint& p : b.points) {
    if (!p.resolved) continue;
    Json pj = Json::object();
    pj["mode"] = p.mode;
    pj["k_rad_per_m"] = p.k;
    pj["omega_rad_per_s"] = p.omega;
    pj["omega_error_rad_per_s"] = p.omega_error;
    pj["width_rad_per_s"] = p.width;
    pj["q"] = p.q;
    pj["phase_velocity_m_per_s"] = p.phase_velocity;
    pj["group_velocity_m_per_s"] = p.group_velocity;
    pj["attenuation_length_m"] = p.attenuation_length;
    pts.push_back(pj);
  }
  j["resolved_points"] = pts;
  j["last_resolved_mode"] = b.last_resolved_mode;
  j["long_wavelength_speed_m_per_s"] = b.long_wavelength.speed;
  j["long_wavelength_speed_error_m_per_s"] = b.long_wavelength.speed_error;
  j["cutoff_rad_per_s"] = b.long_wavelength.cutoff;
  j["cutoff_error_rad_per_s"] = b.long_wavelength.cutoff_error;
  j["fit_points"] = b.long_wavelength.points;
  j["ioffe_regel_rad_per_s"] = std::isfinite(b.ioffe_regel) ? Json(b.ioffe_regel) : Json();
  return j;
}

Json dispersion_json(const DispersionAnalysis& a) {
  Json j = Json::object();
  const Dispersion& d = a.dispersion;
  j["source"] = a.source;
  j["realizations"] = d.realizations;
  j["bands"] = d.bands;
  j["record_s"] = d.record;
  j["resolution_rad_per_s"] = d.resolution;
  j["bin_m"] = a.bin;
  j["lx_m"] = a.lx;
  j["longitudinal"] = branch_json(d.longitudinal);
  j["transverse"] = branch_json(d.transverse);
  Json m = Json::object();
  m["bulk_N_per_m"] = a.moduli.bulk;
  m["shear_N_per_m"] = a.moduli.shear;
  m["density_kg_per_m2"] = a.moduli.density;
  m["c_l_m_per_s"] = a.moduli.c_l;
  m["c_t_m_per_s"] = a.moduli.c_t;
  m["pull_l"] = std::isfinite(a.pull_l) ? Json(a.pull_l) : Json();
  m["pull_t"] = std::isfinite(a.pull_t) ? Json(a.pull_t) : Json();
  j["moduli"] = m;
  Json c = Json::object();
  c["kind"] = a.coherence.kind;
  c["realizations"] = a.coherence.realizations;
  j["coherence"] = c;
  Json dd = Json::object();
  dd["geometry"] = a.decay.geometry;
  dd["length_m"] = std::isfinite(a.decay.length) ? Json(a.decay.length) : Json();
  dd["length_error_m"] = std::isfinite(a.decay.length_error) ? Json(a.decay.length_error) : Json();
  j["depth_decay"] = dd;
  return j;
}

Json summary_json(const Analysis& a) {
  Json root = Json::object();
  root["format"] = "granwave-analysis-summary/2";
  root["kind"] = a.kind;
  root["source"] = a.info.path;
  root["scene_name"] = a.info.scene_name;
  root["seed"] = a.info.seed;
  root["status"] = a.info.status;
  root["run_granwave_version"] = a.info.granwave_version;
  root["run_git_hash"] = a.info.git_hash;
  root["granwave_version"] = GRANWAVE_VERSION;
  root["git_hash"] = GRANWAVE_GIT_HASH;

  Json geo = Json::object();
  geo["cell_m"] = a.info.cell;
  geo["lx_l"] = a.geometry.lx;
  geo["lx_source"] = a.info.lx_source;
  geo["force_height_l"] = a.geometry.force_height;
  geo["strip_height_l"] = a.geometry.strip_height;
  geo["wall_source"] = a.info.wall_source;
  geo["nu"] = a.geometry.nu;
  geo["walls"] = walls_name(a.geometry.rough);
  geo["friction"] = a.info.friction;
  geo["force_N"] = a.info.force();
  geo["mean_force_N"] = a.info.mean_force;
  root["geometry"] = geo;

  if (a.waves) {
    const WaveAnalysis& w = *a.waves;
    Json wj = Json::object();
    wj["component"] = "sigma_yy";
    wj["dt_s"] = w.dt;
    wj["duration_s"] = w.duration;
    wj["resampled"] = w.resampled;
    wj["reference_probe"] = w.reference_probe;
    wj["correlation_window_s"] = w.correlation_window;
    Json probes = Json::array();
    for (const ProbeWaves& p : w.probes) {
      Json pj = Json::object();
      pj["x_l"] = p.x;
      pj["y_l"] = p.y;
      pj["distance_m"] = p.distance;
      pj["arrival_envelope_s"] = p.arrival_envelope;
      pj["arrival_correlation_s"] = p.arrival_correlation;
      pj["correlation_coefficient"] = p.correlation_coefficient;
      pj["arrival_front_s"] = p.arrival_front;
      Json fr = Json::array(), am = Json::array();
      for (const SpectralPeak& pk : p.dominant) fr.push_back(pk.frequency), am.push_back(pk.amplitude);
      pj["dominant_frequencies_Hz"] = fr;
      pj["dominant_amplitudes_N_per_m"] = am;
      pj["spectrum_resolution_Hz"] = p.spectrum.resolution;
      Json ev = Json::array();
      for (const EventCheck& c : p.checks) {
        Json cj = Json::object();
        cj["kind"] = c.kind;
        cj["offline_time_s"] = c.offline_time;
        cj["stored_time_s"] = c.stored_time;
        cj["delta_s"] = c.delta;
        cj["offline_value_N_per_m"] = c.offline_value;
        cj["stored_value_N_per_m"] = c.stored_value;
        cj["match"] = c.match;
        ev.push_back(cj);
      }
      pj["events"] = ev;
      pj["events_match"] = p.events_match;
      probes.push_back(pj);
    }
    wj["probes"] = probes;
    for (auto [name, s] : {std::pair{"envelope", &w.envelope}, {"correlation", &w.correlation}, {"front", &w.front}}) {
      wj[std::string("speed_") + name + "_m_per_s"] = s->speed;
      wj[std::string("speed_") + name + "_error_m_per_s"] = s->speed_error;
      wj[std::string("delay_") + name + "_s"] = s->delay;
    }
    wj["events_stored"] = w.has_stored_events;
    wj["events_match"] = w.has_stored_events ? Json(w.events_match) : Json();
    wj["event_tolerance_s"] = a.options.event_tolerance * w.dt;
    Json notes = Json::array();
    for (const auto& n : w.notes) notes.push_back(n);
    wj["notes"] = notes;
    root["waves"] = wj;
  }

  if (a.dispersion) root["dispersion"] = dispersion_json(*a.dispersion);
  root["has_statics"] = a.has_statics;
  if (!a.has_statics) {
    Json notes = Json::array();
    for (const auto& n : a.notes) notes.push_back(n);
    root["notes"] = notes;
    return root;
  }

  const StaticAnalysis& s = a.statics;
  root["statics"] = statics_json(s);

  Json el = Json::object();
  el["walls"] = walls_name(a.geometry.rough);
  el["follows"] = s.follows;
  el["closest"] = s.closest;
  el["load_width_l"] = a.options.load_width;
  Json refs = Json::object();
  for (const ReferenceComparison& r : s.references) {
    Json rj = Json::object();
    rj["height_l"] = r.problem.height;
    rj["force_height_l"] = r.problem.resolved_force_height();
    slope_json(r.slope_below, "width_slope_below", rj);
    slope_json(r.fwhm_slope_below, "fwhm_slope_below", rj);
    if (r.problem.kind == elastic::ElasticProblem::Kind::Strip) slope_json(r.slope_above, "width_slope_above", rj);
    rj["rms_xx"] = r.rms_xx;
    rj["rms_yy"] = r.rms_yy;
    rj["rms_xy"] = r.rms_xy;
    rj["modes"] = r.modes;
    refs[r.name] = rj;
  }
  el["references"] = refs;
  root["elastic"] = el;

  root["estimates"] = estimates_json(a.estimates);

  Json fits = Json::object();
  if (s.has_fits_below) fits["below"] = comparison_json(s.fits_below);
  if (s.has_fits_above) fits["above"] = comparison_json(s.fits_above);
  fits["weighted"] = !s.rows.empty() && !s.rows.front().yy_error.empty();
  root["fits"] = fits;

  if (a.ensemble) {
    const EnsembleInfo& e = *a.ensemble;
    Json ej = Json::object();
    ej["realizations"] = static_cast<long>(e.seeds.size());
    Json seeds = Json::array(), runs = Json::array();
    for (long sd2 : e.seeds) seeds.push_back(sd2);
    for (const auto& r : e.runs) runs.push_back(r);
    ej["seeds"] = seeds;
    ej["runs"] = runs;
    ej["speed_envelope_m_per_s"] = stats_json(e.speed_envelope);
    ej["speed_correlation_m_per_s"] = stats_json(e.speed_correlation);
    ej["speed_front_m_per_s"] = stats_json(e.speed_front);
    ej["lx_l"] = stats_json(e.lx);
    ej["force_height_l"] = stats_json(e.force_height);
    ej["strip_height_l"] = stats_json(e.strip_height);
    root["ensemble"] = ej;
  }
  Json notes = Json::array();
  for (const auto& n : a.notes) notes.push_back(n);
  root["notes"] = notes;
  return root;
}

std::string summary_text(const Analysis& analysis) {
  return summary_json(analysis).dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string summary_docs() {
  return R"(## summary.json

`summary.json` holds the numbers a script wants; `analysis.h5` holds the arrays (profiles, spectra,
references), each dataset with `units` and `description`. In summary.json every key ends with its
unit: `_m` metres, `_l` units of the coarse-graining cell l (`geometry.cell_m`), `_s` seconds, `_Hz`
hertz, `_m_per_s` m/s, `_rad_per_m` rad/m, `_rad_per_s` rad/s, `_kg_per_m2` kg/m², `_N` newtons,
`_N_per_m` N/m (2D stress). A number without a suffix is
dimensionless, unit 1 (ratios, counts, and the response per unit force σ·l/f: a 2D stress [N/m]
times l [m] over the force [N]); a key with unit – in the table below holds a name or a flag.
Numbers that could not be computed are `null`. x, y are measured from the perturbed grain, y
upward (y < 0: below the force).

| key | unit | meaning |
| --- | --- | --- |
| `format` | – | `granwave-analysis-summary/2` |
| `kind` | – | `run` (one run.h5) or `ensemble` (the mean over realisations, `granwave green`) |
| `source`, `scene_name`, `seed`, `status` | – | the run file analysed, its scene name, seed and status |
| `granwave_version`, `git_hash` | – | of the analysis; `run_granwave_version`, `run_git_hash` of the run |
| `geometry.cell_m` | m | coarse-graining cell l |
| `geometry.lx_l` | l | period in x (`lx_source`: where it came from) |
| `geometry.force_height_l` | l | h₀, force above the bottom wall (height of the layer reference) |
| `geometry.strip_height_l` | l | H, bottom wall to top wall (height of the strip reference); `wall_source` says how the walls were located |
| `geometry.nu` | 1 | Poisson ratio of the references (`analysis.elastic_nu`) |
| `geometry.walls` | – | `rough` (friction > 0) or `smooth`: the walls used for `elastic.follows` and the fits |
| `geometry.friction`, `geometry.force_N`, `geometry.mean_force_N` | 1, N, N | μ_f of the run, \|f\|, ⟨f⟩ |
| `waves.component` | – | the probe component analysed (`sigma_yy`) |
| `waves.dt_s`, `waves.duration_s` | s | sampling interval, time covered after the force; `resampled`: times were not uniform |
| `waves.reference_probe` | 1 | index of the probe nearest the force (cross-correlation reference) |
| `waves.correlation_window_s` | s | the correlation uses dσ/dt from the force to two event peak windows after the latest A |
| `waves.probes[].x_l`, `y_l` | l | probe cell |
| `waves.probes[].distance_m` | m | distance from the force |
| `waves.probes[].arrival_envelope_s` | s | first time the envelope of dσ/dt reaches half its maximum |
| `waves.probes[].arrival_correlation_s` | s | reference arrival + lag of the cross-correlation of dσ/dt; `correlation_coefficient` [1] |
| `waves.probes[].arrival_front_s` | s | front arrival by the event rules (probes/events.h rule 3) |
| `waves.probes[].dominant_frequencies_Hz` | Hz | largest spectral peaks of the rate dσ_yy/dt (amplitude × f; Hann window), largest first |
| `waves.probes[].dominant_amplitudes_N_per_m` | N/m | amplitude of σ_yy there; `spectrum_resolution_Hz`: bin spacing |
| `waves.probes[].events[]` | s, N/m | per kind A, B, A', B': `offline_time_s`, `stored_time_s`, `delta_s`, `offline_value_N_per_m`, `stored_value_N_per_m`, `match` |
| `waves.probes[].events_match` | – | every event of the probe matched |
| `waves.speed_{envelope,correlation,front}_m_per_s` | m/s | wave speed c = 1/slope of arrival time against distance |
| `waves.speed_*_error_m_per_s` | m/s | its standard error (null with two probes) |
| `waves.delay_*_s` | s | intercept of that fit |
| `waves.events_stored`, `waves.events_match` | – | the run stored A/B/A'/B' events; all offline events match them within `event_tolerance_s` (null if none stored) |
| `has_statics` | – | false for a row-source or pulsed run: no Green function, so no `statics`, `elastic`, `estimates`, `fits` |
| `dispersion.source` | – | `point` or `row`: the run's source (a run recorded with `probes.wave_every`) |
| `dispersion.realizations`, `bands` | 1 | runs and depth bands the spectra average |
| `dispersion.record_s`, `resolution_rad_per_s` | s, rad/s | record length T and 2π/T (the peak fit refines ω below it) |
| `dispersion.bin_m`, `lx_m` | m | bin width along x and the period L_x (k = 2π m / L_x) |
| `dispersion.{longitudinal,transverse}.resolved_points[]` | | per resolved mode: `mode` [1], `k_rad_per_m`, `omega_rad_per_s`, `omega_error_rad_per_s`, `width_rad_per_s` (Γ, FWHM), `q` [1] (ω/Γ), `phase_velocity_m_per_s`, `group_velocity_m_per_s`, `attenuation_length_m` (2 v_g/Γ) |
| `dispersion.*.last_resolved_mode` | 1 | the highest m of an unbroken run of resolved peaks from m = 1 |
| `dispersion.*.long_wavelength_speed_m_per_s`, `_error_m_per_s`, `cutoff_rad_per_s`, `cutoff_error_rad_per_s`, `fit_points` | m/s, rad/s, 1 | the fit ω² = c² k² + ω₀² over the long wavelengths (ω₀: the slab's cut-off between walls) |
| `dispersion.*.ioffe_regel_rad_per_s` | rad/s | where Q = ω/Γ falls to π (null: not over the resolved modes) |
| `dispersion.moduli.{bulk_N_per_m, shear_N_per_m, density_kg_per_m2, c_l_m_per_s, c_t_m_per_s}` | N/m, kg/m², m/s | the packing's moduli from its stiffness matrix, √((B+G)/ρ), √(G/ρ) |
| `dispersion.moduli.pull_l`, `pull_t` | 1 | (long-wavelength speed − c from the moduli) / its error |
| `dispersion.coherence.kind`, `realizations` | –, 1 | `ensemble` (over realisations, bias-corrected) or `along x` (one run); the fraction is in analysis.h5 /coherence |
| `dispersion.depth_decay.geometry`, `length_m`, `length_error_m` | –, m | the coherent amplitude's decay length with depth (`plane` or `cylindrical` spreading removed) |
| `statics.rows_y_l` | l | heights of the analysed rows (cells fully inside the packing, y ≠ 0) |
| `statics.width_l` | l | W(y): FWHM of the width model fitted to σ_yy (to −σ_yy above the force), null if unbounded (docs/estimators.md) |
| `statics.fwhm_l` | l | FWHM of the sampled σ_yy: noise narrows it, so it is not an estimate of the mean response's width |
| `statics.peaks` | 1 | number of peaks of ±σ_yy per row (prominence ≥ 25 % of the maximum) |
| `statics.peak_sigma_yy` | 1 | σ_yy·l/f of each row at x = 0 from the width model fitted to it (the sampled maximum is biased up by noise) |
| `statics.force_fraction` | 1 | ∫σ_yy dx / f per row: the fraction of the force crossing it (negative above) |
| `statics.width_slope_below`, `_error` | 1 | W/\|y\| below the force of this field: least-squares slope of W = k\|y\| (the estimate with its resampling error: `estimates`) |
| `statics.width_slope_below_affine`, `_affine_error`, `_intercept_l`, `_points` | 1, 1, l, 1 | fit W = a + k\|y\| |
| `statics.width_slope_above*` | 1 | the same above the force |
| `statics.single_peak` | – | every analysed row has one peak |
| `statics.symmetry.distance_l` | l | \|y\| of the compared row pairs |
| `statics.symmetry.{xx,yy,xy}`, `mean_*` | 1 | ‖σ(x,−\|y\|) ± σ(x,\|y\|)‖/‖σ(x,−\|y\|)‖ (+ for xx, yy; − for xy): 0 = mirror image |
| `elastic.walls` | – | walls of the run |
| `elastic.follows` | – | `layer` or `strip` (with the run's walls): the reference whose σ_yy is closer below the force |
| `elastic.closest` | – | the closest of the four references by σ_yy |
| `elastic.load_width_l` | l | standard deviation of the Gaussian load |
| `elastic.references.<name>` | | `layer_rough`, `layer_smooth`, `strip_rough`, `strip_smooth` |
| `….height_l`, `….force_height_l` | l | height of the body, height of the force above its bottom wall |
| `….width_slope_below*`, `….width_slope_above*` | 1 | W/\|y\| of the reference's fitted widths, as the simulation's |
| `….fwhm_slope_below*` | 1 | W/\|y\| of the reference's sampled FWHM (exact: the reference has no noise) |
| `….rms_xx`, `rms_yy`, `rms_xy` | 1 | ‖σ_sim − σ_ref‖/‖σ_ref‖ over the rows below the force |
| `….modes` | 1 | Fourier modes summed |
| `fits.below`, `fits.above` | | σ_yy fitted per row and jointly (elastic = strip with the run's walls, parabolic, hyperbolic) |
| `….best` | – | lowest reduced χ² of the joint fits |
| `….joint.<model>` | | parameters and their `_error`s: `amplitude` [1] (a fraction of the force), `D_l` [l] (parabolic: s² = 2D\|y\|), `c` [1] and `w_l` [l] (hyperbolic: peaks at x = ±c\|y\|, width w); `amplitude_used` [1] (fitted or fixed); `reduced_chi2`, `chi2` (with `fits.weighted` the residuals are over their standard errors; without, these are the residual variance and sum of squares of σ_yy·l/f), `rms` [1] (of σ_yy·l/f), `dof`, `converged` |
| `….per_row.y_l`, `best`, `reduced_chi2_*` | l, –, 1 | the per-row fits |
| `….best_counts` | 1 | rows won by each model |
| `fits.weighted` | – | the fits used per-point standard errors (ensemble) |
| `ensemble.realizations`, `seeds`, `runs` | – | (kind `ensemble`) the realisations averaged |
| `ensemble.speed_*_m_per_s` | m/s | `mean`, `std_dev`, `std_error`, `n` of the per-realisation wave speeds |
| `ensemble.{lx,force_height,strip_height}_l` | l | the geometry over the realisations (the mean is used) |
| `estimates.method`, `realizations` | – | `jackknife over realisations` (ensemble) or `fit (one run)`; k |
| `estimates.<name>` | | each an estimate of the ensemble-mean response (docs/estimators.md): `value` (jackknife bias-corrected), `error` (jackknife standard error over realisations; one run: the fit's), `plain` (the statistic of the mean field), `bias` (plain − value), `realizations` |
| `estimates.width_slope_below`, `width_slope_above` | 1 | W/\|y\| |
| `estimates.width_slope_below_convergence` | 1 | the W/\|y\| estimate from the first ⌈k/4⌉, ⌈k/2⌉ and k realisations; `settled`: each within 2 errors of the last |
| `estimates.rows.y_l`, `width_l`, `width_error_l`, `peak`, `peak_error` | l, l, l, 1, 1 | W(y) and the fitted peak of ±σ_yy·l/f per row, with errors |
| `estimates.misfit.<reference>.{xx,yy,xy}` | 1 | ‖μ − σ_ref‖/‖σ_ref‖ below the force with the noise removed (one run: not removed) |
| `estimates.symmetry.{xx,yy,xy}` | 1 | up–down symmetry pooled over the mirrored rows (as `statics.symmetry`), noise removed (one run: not removed) |
| `estimates.wall_shear`, `wall_row_y_l` | 1, l | fitted peak \|σ_xy\|·l/f on the analysed row nearest the bottom wall (the rough-wall strip's shape), and that row |
| `notes`, `waves.notes`, `statics.notes` | – | what could not be computed, and why |
)";
}

}  // namespace granwave::analysis
