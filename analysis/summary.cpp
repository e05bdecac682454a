#include "analysis/summary.h"

#include <map>

#include "granwave_version.h"

namespace granwave::analysis {

namespace {

/// Suffix of a fit parameter's unit in summary.json.
std::string param_key(const std::string& name) {
  if (name == "D" || name == "w") return name + "_l";
  return name;  // c [-], amplitude [f]
}

Json fit_json(const FitResult& r) {
  Json j = Json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    j.set(param_key(r.names[i]), r.params[i]);
    j.set(param_key(r.names[i]) + "_error", r.std_errors[i]);
  }
  j.set("amplitude_used", r.amplitude);
  j.set("reduced_chi2", r.reduced_chi2);
  j.set("chi2", r.chi2);
  j.set("rms_per_l", r.rms);
  j.set("dof", r.dof);
  j.set("converged", r.converged);
  return j;
}

Json comparison_json(const TheoryComparison& c) {
  Json j = Json::object();
  j.set("best", to_string(c.best));
  Json joint = Json::object();
  joint.set("elastic", fit_json(c.elastic));
  joint.set("parabolic", fit_json(c.parabolic));
  joint.set("hyperbolic", fit_json(c.hyperbolic));
  j.set("joint", joint);
  Json y = Json::array(), best = Json::array(), ce = Json::array(), cp = Json::array(), ch = Json::array();
  std::map<std::string, long> counts{{"elastic", 0}, {"parabolic", 0}, {"hyperbolic", 0}};
  for (const auto& h : c.heights) {
    y.push(h.y);
    best.push(to_string(h.best));
    ++counts[to_string(h.best)];
    ce.push(h.elastic.reduced_chi2);
    cp.push(h.parabolic.reduced_chi2);
    ch.push(h.hyperbolic.reduced_chi2);
  }
  Json per = Json::object();
  per.set("y_l", y);
  per.set("best", best);
  per.set("reduced_chi2_elastic", ce);
  per.set("reduced_chi2_parabolic", cp);
  per.set("reduced_chi2_hyperbolic", ch);
  j.set("per_row", per);
  Json cnt = Json::object();
  for (const auto& [k, v] : counts) cnt.set(k, v);
  j.set("best_counts", cnt);
  return j;
}

void slope_json(const WidthSlope& s, const std::string& prefix, Json& j) {
  j.set(prefix, s.slope_origin);
  j.set(prefix + "_error", s.slope_origin_error);
  j.set(prefix + "_affine", s.slope);
  j.set(prefix + "_affine_error", s.slope_error);
  j.set(prefix + "_intercept_l", s.intercept);
  j.set(prefix + "_points", s.n);
}

Json stats_json(const probes::ScalarStats& s) {
  Json j = Json::object();
  j.set("mean", s.mean);
  j.set("std_dev", s.std_dev);
  j.set("std_error", s.std_error);
  j.set("n", s.n);
  return j;
}

}  // namespace

Json summary_json(const Analysis& a) {
  Json root = Json::object();
  root.set("format", "granwave-analysis-summary/1");
  root.set("kind", a.kind);
  root.set("source", a.info.path);
  root.set("scene_name", a.info.scene_name);
  root.set("seed", a.info.seed);
  root.set("status", a.info.status);
  root.set("run_granwave_version", a.info.granwave_version);
  root.set("run_git_hash", a.info.git_hash);
  root.set("granwave_version", GRANWAVE_VERSION);
  root.set("git_hash", GRANWAVE_GIT_HASH);

  Json geo = Json::object();
  geo.set("cell_m", a.info.cell);
  geo.set("lx_l", a.geometry.lx);
  geo.set("lx_source", a.info.lx_source);
  geo.set("force_height_l", a.geometry.force_height);
  geo.set("strip_height_l", a.geometry.strip_height);
  geo.set("wall_source", a.info.wall_source);
  geo.set("nu", a.geometry.nu);
  geo.set("walls", walls_name(a.geometry.rough));
  geo.set("friction", a.info.friction);
  geo.set("force_N", a.info.force());
  geo.set("mean_force_N", a.info.mean_force);
  root.set("geometry", geo);

  if (a.waves) {
    const WaveAnalysis& w = *a.waves;
    Json wj = Json::object();
    wj.set("component", "sigma_yy");
    wj.set("dt_s", w.dt);
    wj.set("duration_s", w.duration);
    wj.set("resampled", w.resampled);
    wj.set("reference_probe", w.reference_probe);
    wj.set("correlation_window_s", w.correlation_window);
    Json probes = Json::array();
    for (const ProbeWaves& p : w.probes) {
      Json pj = Json::object();
      pj.set("x_l", p.x);
      pj.set("y_l", p.y);
      pj.set("distance_m", p.distance);
      pj.set("arrival_envelope_s", p.arrival_envelope);
      pj.set("arrival_correlation_s", p.arrival_correlation);
      pj.set("correlation_coefficient", p.correlation_coefficient);
      pj.set("arrival_front_s", p.arrival_front);
      Json fr = Json::array(), am = Json::array();
      for (const SpectralPeak& pk : p.dominant) fr.push(pk.frequency), am.push(pk.amplitude);
      pj.set("dominant_frequencies_Hz", fr);
      pj.set("dominant_amplitudes_N_per_m", am);
      pj.set("spectrum_resolution_Hz", p.spectrum.resolution);
      Json ev = Json::array();
      for (const EventCheck& c : p.checks) {
        Json cj = Json::object();
        cj.set("kind", c.kind);
        cj.set("offline_time_s", c.offline_time);
        cj.set("stored_time_s", c.stored_time);
        cj.set("delta_s", c.delta);
        cj.set("offline_value_N_per_m", c.offline_value);
        cj.set("stored_value_N_per_m", c.stored_value);
        cj.set("match", c.match);
        ev.push(cj);
      }
      pj.set("events", ev);
      pj.set("events_match", p.events_match);
      probes.push(pj);
    }
    wj.set("probes", probes);
    for (auto [name, s] : {std::pair{"envelope", &w.envelope}, {"correlation", &w.correlation}, {"front", &w.front}}) {
      wj.set(std::string("speed_") + name + "_m_per_s", s->speed);
      wj.set(std::string("speed_") + name + "_error_m_per_s", s->speed_error);
      wj.set(std::string("delay_") + name + "_s", s->delay);
    }
    wj.set("events_stored", w.has_stored_events);
    wj.set("events_match", w.has_stored_events ? Json(w.events_match) : Json());
    wj.set("event_tolerance_s", a.options.event_tolerance * w.dt);
    Json notes = Json::array();
    for (const auto& n : w.notes) notes.push(n);
    wj.set("notes", notes);
    root.set("waves", wj);
  }

  const StaticAnalysis& s = a.statics;
  Json st = Json::object();
  Json y = Json::array(), wd = Json::array(), pk = Json::array(), yy0 = Json::array(), area = Json::array();
  for (const RowProfile& r : s.rows) {
    y.push(r.y);
    wd.push(r.fwhm.width);
    pk.push(r.peaks);
    yy0.push(r.fwhm.peak_value * (r.y > 0 ? -1.0 : 1.0));
    double sum = 0;
    for (std::size_t j = 0; j + 1 < s.x.size(); ++j) sum += 0.5 * (r.yy[j] + r.yy[j + 1]) * (s.x[j + 1] - s.x[j]);
    area.push(sum);
  }
  st.set("rows_y_l", y);
  st.set("fwhm_l", wd);
  st.set("peaks", pk);
  st.set("peak_sigma_yy_per_l", yy0);
  st.set("force_fraction", area);
  slope_json(s.slope_below, "width_slope_below", st);
  slope_json(s.slope_above, "width_slope_above", st);
  st.set("single_peak", s.single_peak);
  Json sym = Json::object();
  Json sd = Json::array(), sx = Json::array(), sy = Json::array(), sxy = Json::array();
  for (const SymmetryAt& m : s.symmetry) sd.push(m.distance), sx.push(m.xx), sy.push(m.yy), sxy.push(m.xy);
  sym.set("distance_l", sd);
  sym.set("xx", sx);
  sym.set("yy", sy);
  sym.set("xy", sxy);
  sym.set("mean_xx", s.symmetry_xx.mean);
  sym.set("mean_yy", s.symmetry_yy.mean);
  sym.set("mean_xy", s.symmetry_xy.mean);
  st.set("symmetry", sym);
  Json snotes = Json::array();
  for (const auto& n : s.notes) snotes.push(n);
  st.set("notes", snotes);
  root.set("statics", st);

  Json el = Json::object();
  el.set("walls", walls_name(a.geometry.rough));
  el.set("follows", s.follows);
  el.set("closest", s.closest);
  el.set("load_width_l", a.options.load_width);
  Json refs = Json::object();
  for (const ReferenceComparison& r : s.references) {
    Json rj = Json::object();
    rj.set("height_l", r.problem.height);
    rj.set("force_height_l", r.problem.resolved_force_height());
    slope_json(r.slope_below, "width_slope_below", rj);
    if (r.problem.kind == elastic::ElasticProblem::Kind::Strip) slope_json(r.slope_above, "width_slope_above", rj);
    rj.set("rms_xx", r.rms_xx);
    rj.set("rms_yy", r.rms_yy);
    rj.set("rms_xy", r.rms_xy);
    rj.set("modes", r.modes);
    refs.set(r.name, rj);
  }
  el.set("references", refs);
  root.set("elastic", el);

  Json fits = Json::object();
  if (s.has_fits_below) fits.set("below", comparison_json(s.fits_below));
  if (s.has_fits_above) fits.set("above", comparison_json(s.fits_above));
  fits.set("weighted", !s.rows.empty() && !s.rows.front().yy_error.empty());
  root.set("fits", fits);

  if (a.ensemble) {
    const EnsembleInfo& e = *a.ensemble;
    Json ej = Json::object();
    ej.set("realizations", static_cast<long>(e.seeds.size()));
    Json seeds = Json::array(), runs = Json::array();
    for (long sd2 : e.seeds) seeds.push(sd2);
    for (const auto& r : e.runs) runs.push(r);
    ej.set("seeds", seeds);
    ej.set("runs", runs);
    ej.set("speed_envelope_m_per_s", stats_json(e.speed_envelope));
    ej.set("speed_correlation_m_per_s", stats_json(e.speed_correlation));
    ej.set("speed_front_m_per_s", stats_json(e.speed_front));
    ej.set("width_slope_below", stats_json(e.width_slope_below));
    ej.set("lx_l", stats_json(e.lx));
    ej.set("force_height_l", stats_json(e.force_height));
    ej.set("strip_height_l", stats_json(e.strip_height));
    root.set("ensemble", ej);
  }
  Json notes = Json::array();
  for (const auto& n : a.notes) notes.push(n);
  root.set("notes", notes);
  return root;
}

std::string summary_docs() {
  return R"(## summary.json

`summary.json` holds the numbers a script wants; `analysis.h5` holds the arrays (profiles, spectra,
references), each dataset with `units` and `description`. In summary.json every key ends with its
unit: `_m` metres, `_l` units of the coarse-graining cell l, `_s` seconds, `_Hz` hertz, `_m_per_s`
m/s, `_N` newtons, `_N_per_m` N/m (2D stress), `_per_l` stress per unit force σ·l/f in 1/l; keys
without a suffix are dimensionless (ratios, counts, flags, names). Numbers that could not be
computed are `null`. x, y are measured from the perturbed grain, y upward (y < 0: below the force).

| key | unit | meaning |
| --- | --- | --- |
| `format` | – | `granwave-analysis-summary/1` |
| `kind` | – | `run` (one run.h5) or `ensemble` (the mean over realisations, `granwave green`) |
| `source`, `scene_name`, `seed`, `status` | – | the run file analysed, its scene name, seed and status |
| `granwave_version`, `git_hash` | – | of the analysis; `run_granwave_version`, `run_git_hash` of the run |
| `geometry.cell_m` | m | coarse-graining cell l |
| `geometry.lx_l` | l | period in x (`lx_source`: where it came from) |
| `geometry.force_height_l` | l | h₀, force above the bottom wall (height of the layer reference) |
| `geometry.strip_height_l` | l | H, bottom wall to top wall (height of the strip reference); `wall_source` says how the walls were located |
| `geometry.nu` | – | Poisson ratio of the references (`analysis.elastic_nu`) |
| `geometry.walls` | – | `rough` (friction > 0) or `smooth`: the walls used for `elastic.follows` and the fits |
| `geometry.friction`, `geometry.force_N`, `geometry.mean_force_N` | –, N, N | μ_f of the run, \|f\|, ⟨f⟩ |
| `waves.component` | – | the probe component analysed (`sigma_yy`) |
| `waves.dt_s`, `waves.duration_s` | s | sampling interval, time covered after the force; `resampled`: times were not uniform |
| `waves.reference_probe` | – | index of the probe nearest the force (cross-correlation reference) |
| `waves.correlation_window_s` | s | the correlation uses dσ/dt from the force to two event peak windows after the latest A |
| `waves.probes[].x_l`, `y_l` | l | probe cell |
| `waves.probes[].distance_m` | m | distance from the force |
| `waves.probes[].arrival_envelope_s` | s | first time the envelope of dσ/dt reaches half its maximum |
| `waves.probes[].arrival_correlation_s` | s | reference arrival + lag of the cross-correlation of dσ/dt; `correlation_coefficient` [–] |
| `waves.probes[].arrival_front_s` | s | front arrival by the event rules (probes/events.h rule 3) |
| `waves.probes[].dominant_frequencies_Hz` | Hz | largest spectral peaks of the rate dσ_yy/dt (amplitude × f; Hann window), largest first |
| `waves.probes[].dominant_amplitudes_N_per_m` | N/m | amplitude of σ_yy there; `spectrum_resolution_Hz`: bin spacing |
| `waves.probes[].events[]` | s, N/m | per kind A, B, A', B': `offline_time_s`, `stored_time_s`, `delta_s`, `offline_value_N_per_m`, `stored_value_N_per_m`, `match` |
| `waves.probes[].events_match` | – | every event of the probe matched |
| `waves.speed_{envelope,correlation,front}_m_per_s` | m/s | wave speed c = 1/slope of arrival time against distance |
| `waves.speed_*_error_m_per_s` | m/s | its standard error (null with two probes) |
| `waves.delay_*_s` | s | intercept of that fit |
| `waves.events_stored`, `waves.events_match` | – | the run stored A/B/A'/B' events; all offline events match them within `event_tolerance_s` (null if none stored) |
| `statics.rows_y_l` | l | heights of the analysed rows (cells fully inside the packing, y ≠ 0) |
| `statics.fwhm_l` | l | full width at half maximum of σ_yy (of −σ_yy above the force), null if unbounded |
| `statics.peaks` | – | number of peaks of ±σ_yy per row (prominence ≥ 25 % of the maximum) |
| `statics.peak_sigma_yy_per_l` | 1/l | σ_yy·l/f at the peak of each row |
| `statics.force_fraction` | – | ∫σ_yy dx / f per row: the fraction of the force crossing it (negative above) |
| `statics.width_slope_below`, `_error` | – | W/\|y\| below the force: least-squares slope of W = k\|y\| |
| `statics.width_slope_below_affine`, `_affine_error`, `_intercept_l`, `_points` | –, –, l, – | fit W = a + k\|y\| |
| `statics.width_slope_above*` | – | the same above the force |
| `statics.single_peak` | – | every analysed row has one peak |
| `statics.symmetry.distance_l` | l | \|y\| of the compared row pairs |
| `statics.symmetry.{xx,yy,xy}`, `mean_*` | – | ‖σ(x,−\|y\|) ± σ(x,\|y\|)‖/‖σ(x,−\|y\|)‖ (+ for xx, yy; − for xy): 0 = mirror image |
| `elastic.walls` | – | walls of the run |
| `elastic.follows` | – | `layer` or `strip` (with the run's walls): the reference whose σ_yy is closer below the force |
| `elastic.closest` | – | the closest of the four references by σ_yy |
| `elastic.load_width_l` | l | standard deviation of the Gaussian load |
| `elastic.references.<name>` | | `layer_rough`, `layer_smooth`, `strip_rough`, `strip_smooth` |
| `….height_l`, `….force_height_l` | l | height of the body, height of the force above its bottom wall |
| `….width_slope_below*`, `….width_slope_above*` | – | W/\|y\| of the reference, same fits as the simulation's |
| `….rms_xx`, `rms_yy`, `rms_xy` | – | ‖σ_sim − σ_ref‖/‖σ_ref‖ over the rows below the force |
| `….modes` | – | Fourier modes summed |
| `fits.below`, `fits.above` | | σ_yy fitted per row and jointly (elastic = strip with the run's walls, parabolic, hyperbolic) |
| `….best` | – | lowest reduced χ² of the joint fits |
| `….joint.<model>` | | parameters and their `_error`s: `amplitude` [f, fraction of the force], `D_l` [l] (parabolic: s² = 2D\|y\|), `c` [–] and `w_l` [l] (hyperbolic: peaks at x = ±c\|y\|, width w); `amplitude_used` [f] (fitted or fixed); `reduced_chi2`, `chi2` (dimensionless when `fits.weighted`, else the residual variance in (1/l)² and the residual sum of squares), `rms_per_l` [1/l], `dof`, `converged` |
| `….per_row.y_l`, `best`, `reduced_chi2_*` | l, –, – | the per-row fits |
| `….best_counts` | – | rows won by each model |
| `fits.weighted` | – | the fits used per-point standard errors (ensemble) |
| `ensemble.realizations`, `seeds`, `runs` | – | (kind `ensemble`) the realisations averaged |
| `ensemble.speed_*_m_per_s` | m/s | `mean`, `std_dev`, `std_error`, `n` of the per-realisation wave speeds |
| `ensemble.width_slope_below` | – | the same for each realisation's own W/\|y\| |
| `ensemble.{lx,force_height,strip_height}_l` | l | the geometry over the realisations (the mean is used) |
| `notes`, `waves.notes`, `statics.notes` | – | what could not be computed, and why |
)";
}

}  // namespace granwave::analysis
