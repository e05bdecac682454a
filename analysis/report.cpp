#include "analysis/report.h"

#include <cmath>
#include <map>
#include <utility>
#include <sstream>
#include <vector>

#include "analysis/number_text.h"
#include "analysis/paper_values.h"
#include "analysis/summary.h"
#include "granwave_version.h"

namespace granwave::analysis {

using detail::num;
using detail::pm;

namespace {

std::string us(double s) { return num(s * 1e6); }  // seconds → µs text

std::string fit_params(const FitResult& r) {
  std::string out;
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    if (i) out += ", ";
    const std::string& n = r.names[i];
    const std::string unit = n == "D" || n == "w" ? " l" : n == "amplitude" ? " f" : "";
    out += n + " = " + pm(r.params[i], r.std_errors[i]) + unit;
  }
  return out.empty() ? "(none fitted)" : out;
}

void fits_section(std::ostringstream& md, const TheoryComparison& c, const char* side) {
  md << "\n### σ_yy " << side << " the force\n\n";
  md << "| model | joint parameters | reduced χ² | RMS of σ_yy·l/f [1] | dof | rows won |\n| --- | --- | --- | --- | --- | --- |\n";
  std::map<Model, int> won;
  for (const auto& h : c.heights) ++won[h.best];
  for (const FitResult* r : {&c.elastic, &c.parabolic, &c.hyperbolic})
    md << "| " << to_string(r->model) << (r->model == c.best ? " **(best)**" : "") << " | " << fit_params(*r) << " | "
       << num(r->reduced_chi2) << " | " << num(r->rms) << " | " << r->dof << " | " << won[r->model] << " of "
       << c.heights.size() << " |\n";
  md << "\nPer row (reduced χ²):\n\n| y [l] | elastic | parabolic | hyperbolic | best |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& h : c.heights)
    md << "| " << num(h.y) << " | " << num(h.elastic.reduced_chi2) << " | " << num(h.parabolic.reduced_chi2) << " | "
       << num(h.hyperbolic.reduced_chi2) << " | " << to_string(h.best) << " |\n";
}

}  // namespace

std::string wave_speed_guidance() {
  return "Which speed to quote: the **event front**. It times the rising edge of σ_yy itself (the last crossing of "
         "10 % of the first maximum A before A, probes/events.h rule 3), independent of the amplitude and of any "
         "threshold: the arrival of the wave. The envelope (first time |analytic(dσ/dt)| reaches half its maximum) "
         "and the cross-correlation (lag of dσ/dt behind the probe nearest the force, over the direct passage) time "
         "the bulk of the pulse instead. The three agree within their standard errors when the pulse keeps its "
         "shape from probe to probe (a front of fixed shape: within 1 % in tests/analysis/test_analysis.cpp); in a "
         "packing the pulse broadens with distance (dispersion of the contact network, damping, scattering by "
         "disorder), so they differ, and their spread measures that broadening, not an error of the fit. With "
         "fewer than three probe distances or a standard error of more than a few % none of them is reliable.\n";
}

namespace {

std::string estimate_text(const Estimate& e) {
  std::string t = pm(e.value, e.error);
  if (std::isfinite(e.bias)) t += " (bias " + num(-e.bias, 2) + " corrected)";
  return t;
}

/// The estimates of the ensemble-mean response (analysis/estimators.h), with W/|y|'s convergence.
void estimates_section(std::ostringstream& md, const StaticEstimates& e) {
  md << "### Estimates of the mean response (" << e.method << ", " << e.realizations << " realisation"
     << (e.realizations == 1 ? "" : "s") << "; docs/estimators.md)\n\n";
  md << "| quantity | estimate ± standard error |\n| --- | --- |\n";
  md << "| W/\\|y\\| below the force | **" << estimate_text(e.width_slope_below) << "** |\n";
  md << "| W/\\|y\\| above the force | " << estimate_text(e.width_slope_above) << " |\n";
  if (std::isfinite(e.wall_row_y))
    md << "| wall shear, fitted peak \\|σ_xy\\|·l/f at y = " << num(e.wall_row_y) << " l [1] | " << estimate_text(e.wall_shear) << " |\n";
  if (std::isfinite(e.symmetry_yy.plain))
    md << "| up–down symmetry of σ_xx, σ_yy, σ_xy (0 = mirror image" << (e.realizations > 1 ? ", noise removed" : "")
       << ") | " << estimate_text(e.symmetry_xx) << "; " << estimate_text(e.symmetry_yy) << "; "
       << estimate_text(e.symmetry_xy) << " |\n";
  for (std::size_t r = 0; r < e.references.size(); ++r)
    md << "| misfit of σ_yy against " << e.references[r] << (e.realizations > 1 ? ", noise removed" : "") << " | "
       << estimate_text(e.misfit_yy[r]) << " |\n";
  md << "\nW/|y| below from the first k realisations:";
  for (const ConvergencePoint& p : e.width_convergence) md << " k = " << p.realizations << ": " << pm(p.estimate.value, p.estimate.error) << ";";
  md << (e.width_convergence.size() < 2 ? " one point only.\n\n"
         : e.settled ? " **settled** (each within 2 errors of the last).\n\n"
                     : " **not settled**: an earlier estimate is more than 2 errors from the last; add realisations.\n\n");
}

/// Title, source, versions and the analysis notes.
void header_section(std::ostringstream& md, const Analysis& a) {
  const RunInfo& in = a.info;
  md << "# granwave analysis: " << (in.scene_name.empty() ? "run" : in.scene_name);
  if (a.ensemble) md << " (ensemble of " << a.ensemble->seeds.size() << " realisations)";
  md << "\n\n";
  md << "- source: `" << in.path << "`" << (a.ensemble ? " (first realisation)" : "") << "\n";
  md << "- seed " << in.seed << ", status " << in.status << ", run made by granwave " << in.granwave_version << " ("
     << in.git_hash << "); analysed by granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH ")\n";
  for (const auto& n : a.notes) md << "- note: " << n << "\n";
}

/// The cell, the period, the heights, the force, the walls and ν.
void geometry_section(std::ostringstream& md, const Analysis& a) {
  const RunInfo& in = a.info;
  const Geometry& g = a.geometry;
  md << "\n## Geometry\n\n| quantity | value |\n| --- | --- |\n";
  md << "| cell l | " << num(in.cell * 1e3) << " mm |\n";
  md << "| period L_x | " << num(g.lx) << " l = " << num(g.lx * in.cell * 1e3) << " mm (" << in.lx_source << ") |\n";
  md << "| force above the bottom wall h₀ | " << num(g.force_height) << " l |\n";
  md << "| wall to wall H | " << num(g.strip_height) << " l (walls: " << in.wall_source << ") |\n";
  md << "| point force \\|f\\| | " << num(in.force()) << " N";
  if (std::isfinite(in.mean_force) && in.mean_force > 0) md << " = " << num(in.force() / in.mean_force) << " ⟨f⟩";
  md << " |\n| friction μ_f | " << num(in.friction) << " → " << walls_name(g.rough) << " walls |\n";
  md << "| Poisson ratio ν of the references | " << num(g.nu) << " |\n";
  if (a.ensemble) {
    const EnsembleInfo& e = *a.ensemble;
    md << "| L_x, h₀, H over realisations | " << pm(e.lx.mean, e.lx.std_dev) << " l, " << pm(e.force_height.mean, e.force_height.std_dev)
       << " l, " << pm(e.strip_height.mean, e.strip_height.std_dev) << " l (mean ± standard deviation) |\n";
  }
}

/// The arrivals, dominant frequencies and speeds at the probes.
void arrivals_section(std::ostringstream& md, const WaveAnalysis& w, const AnalysisOptions& options) {
  md << "\n## Waves (σ_yy at the probes)\n\n";
  md << "Sampling interval " << num(w.dt * 1e9) << " ns over " << us(w.duration) << " µs after the force"
     << (w.resampled ? " (resampled onto a uniform step)" : "")
     << ". Arrivals: envelope of the analytic signal of dσ_yy/dt (first time at "
     << num(100 * options.envelope_fraction) << " % of its maximum); cross-correlation of dσ_yy/dt with probe "
     << w.reference_probe << " (nearest the force) over the direct passage, the first " << us(w.correlation_window)
     << " µs; front of the event rules (probes/events.h rule 3).\n\n";
  md << "| probe | x, y [l] | distance [mm] | arrival: envelope [µs] | correlation [µs] (coef.) | front [µs] | dominant frequencies [kHz] (amplitude [N/m]) |\n";
  md << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < w.probes.size(); ++p) {
    const ProbeWaves& pw = w.probes[p];
    std::string fr;
    for (const SpectralPeak& pk : pw.dominant) fr += (fr.empty() ? "" : ", ") + num(pk.frequency * 1e-3) + " (" + num(pk.amplitude, 3) + ")";
    md << "| " << p << " | " << num(pw.x) << ", " << num(pw.y) << " | " << num(pw.distance * 1e3) << " | "
       << us(pw.arrival_envelope) << " | " << us(pw.arrival_correlation) << " (" << num(pw.correlation_coefficient, 3)
       << ") | " << us(pw.arrival_front) << " | " << (fr.empty() ? "n/a" : fr) << " |\n";
  }
  md << "\nWave speed, c = 1/slope of arrival time against distance (standard errors from the fit residuals):\n\n";
  md << "| arrivals | c [m/s] | delay t₀ [µs] | probes |\n| --- | --- | --- | --- |\n";
  for (auto [name, sp] : {std::pair{"envelope", &w.envelope}, {"cross-correlation", &w.correlation}, {"event front", &w.front}})
    md << "| " << name << " | " << pm(sp->speed, sp->speed_error) << " | " << pm(sp->delay * 1e6, sp->delay_error * 1e6)
       << " | " << sp->fit.points << " |\n";
  md << "\n" << wave_speed_guidance() << "\n";
}

/// The offline events A, B, A', B' against the run's /events, and the wave notes.
void events_section(std::ostringstream& md, const WaveAnalysis& w, const AnalysisOptions& options) {
  md << "\n### Events A, B, A', B' (offline rules vs the run's /events)\n\n";
  if (!w.has_stored_events) {
    md << "The run stored no A/B/A'/B' events; offline times only.\n\n";
  } else {
    md << (w.events_match ? "**The offline events match the stored ones**" : "**The offline events do NOT match the stored ones**")
       << " (tolerance " << num(options.event_tolerance) << " samples = " << us(options.event_tolerance * w.dt) << " µs).\n\n";
  }
  md << "| probe | event | offline t [µs] | stored t [µs] | Δt [µs] | offline σ [N/m] | stored σ [N/m] | match |\n";
  md << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < w.probes.size(); ++p)
    for (const EventCheck& c : w.probes[p].checks)
      md << "| " << p << " | " << c.kind << " | " << us(c.offline_time) << " | " << us(c.stored_time) << " | " << us(c.delta)
         << " | " << num(c.offline_value) << " | " << num(c.stored_value) << " | "
         << (w.has_stored_events ? (c.match ? "yes" : "**no**") : "–") << " |\n";
  for (const auto& n : w.notes) md << "\n- note: " << n;
  md << "\n";
}

/// The rows of the static response, the width slopes, the estimates, the peaks and the symmetry.
void static_section(std::ostringstream& md, const Analysis& a) {
  const RunInfo& in = a.info;
  const StaticAnalysis& s = a.statics;
  md << "\n## Static response\n\n";
  md << "Stresses per unit force, σ·l/f [1] (a 2D stress times l over f: multiply by f/l = " << num(in.force() / in.cell) << " N/m"
     << (a.ensemble ? " for the first realisation" : "") << " for N/m), compression positive";
  if (!s.rows.empty() && !s.rows.front().yy_error.empty()) md << "; ensemble mean with standard errors used as fit weights";
  md << ". Rows whose cells lie fully inside the packing, y ≠ 0; W = FWHM of the width model fitted to σ_yy (to −σ_yy "
        "above the force; docs/estimators.md), FWHM = that of the sampled profile, which noise narrows.\n\n";
  md << "| y [l] | σ_yy(0)·l/f, fitted [1] | ∫σ_yy dx / f [1] | σ_xx(0)·l/f [1] | max \\|σ_xy\\|·l/f [1] | W [l] | W/\\|y\\| | FWHM [l] | peaks |\n";
  md << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::size_t i0 = 0;
  for (std::size_t j = 0; j < s.x.size(); ++j)
    if (std::abs(s.x[j]) < std::abs(s.x[i0])) i0 = j;
  for (const RowProfile& r : s.rows) {
    double area = 0, mxy = 0;
    for (std::size_t j = 0; j + 1 < s.x.size(); ++j) area += 0.5 * (r.yy[j] + r.yy[j + 1]) * (s.x[j + 1] - s.x[j]);
    for (double v : r.xy) mxy = std::max(mxy, std::abs(v));
    md << "| " << num(r.y) << " | " << num(r.width.peak * (r.y > 0 ? -1 : 1)) << " | " << num(area, 3) << " | "
       << num(r.xx[i0]) << " | " << num(mxy) << " | " << num(r.width.width) << " | " << num(r.width.width / std::abs(r.y), 3)
       << " | " << num(r.fwhm.width) << " | " << r.peaks << " |\n";
  }
  md << "\nWidth slope (least squares, W = k|y|): below the force **W/|y| = " << pm(s.slope_below.slope_origin, s.slope_below.slope_origin_error)
     << "** (" << s.slope_below.n << " rows; with intercept k = " << pm(s.slope_below.slope, s.slope_below.slope_error)
     << ", a = " << pm(s.slope_below.intercept, s.slope_below.intercept_error) << " l); above W/|y| = "
     << pm(s.slope_above.slope_origin, s.slope_above.slope_origin_error) << " (" << s.slope_above.n
     << " rows) of this field's widths; the estimate with its error over realisations is under Estimates. Paper ("
     << paper_values_file() << "): " << paper_value("width_simulation").text << " (simulation), "
     << paper_value("width_elastic").text << " (elastic), " << paper_value("width_pressures").text
     << " across pressures.\n\n";
  estimates_section(md, a.estimates);
  md << "Peaks of σ_yy: " << (s.single_peak ? "**one at every depth** (elastic or parabolic, not hyperbolic)"
                                             : "not a single peak at every depth (see the table)") << ".\n\n";
  if (!s.symmetry.empty()) {
    md << "Up–down symmetry ‖σ(x,−|y|) ± σ(x,|y|)‖/‖σ(x,−|y|)‖ (+ for σ_xx, σ_yy, odd in y; − for σ_xy, even; 0 = the dilatation above mirrors the compression below): mean over "
       << s.symmetry.size() << " distances σ_xx " << num(s.symmetry_xx.mean, 3) << ", σ_yy " << num(s.symmetry_yy.mean, 3)
       << ", σ_xy " << num(s.symmetry_xy.mean, 3) << ".\n\n| \\|y\\| [l] | σ_xx | σ_yy | σ_xy |\n| --- | --- | --- | --- |\n";
    for (const SymmetryAt& m : s.symmetry)
      md << "| " << num(m.distance) << " | " << num(m.xx, 3) << " | " << num(m.yy, 3) << " | " << num(m.xy, 3) << " |\n";
  }
}

/// The four elastic references against the simulation, and which one it follows.
void references_section(std::ostringstream& md, const Analysis& a) {
  const Geometry& g = a.geometry;
  const StaticAnalysis& s = a.statics;
  md << "\n## Elastic references (ν = " << num(g.nu) << ", Gaussian load of s = " << num(a.options.load_width) << " l)\n\n";
  md << "(a) layer: from the force to the bottom wall, h₀ = " << num(g.force_height) << " l, the whole force below it; "
     << "(b) strip: wall to wall, H = " << num(g.strip_height) << " l, force at h₀. RMS = ‖σ_sim − σ_ref‖/‖σ_ref‖ over the rows below the force.\n\n";
  md << "| | W/\\|y\\| below | W/\\|y\\| above | RMS σ_xx | RMS σ_yy | RMS σ_xy | modes |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  md << "| **simulation** | " << pm(s.slope_below.slope_origin, s.slope_below.slope_origin_error) << " | "
     << pm(s.slope_above.slope_origin, s.slope_above.slope_origin_error) << " | | | | |\n";
  for (const ReferenceComparison& r : s.references) {
    const bool strip = r.problem.kind == elastic::ElasticProblem::Kind::Strip;
    md << "| " << r.name << " | " << num(r.slope_below.slope_origin) << " | " << (strip ? num(r.slope_above.slope_origin) : "–")
       << " | " << num(r.rms_xx, 3) << " | " << num(r.rms_yy, 3) << " | " << num(r.rms_xy, 3) << " | " << r.modes << " |\n";
  }
  if (!s.follows.empty()) {
    const std::string walls = walls_name(g.rough);
    md << "\nWith the run's " << walls << " walls the simulation **follows the " << s.follows << "** ("
       << (s.follows == "strip" ? "b" : "a") << "): ";
    for (const ReferenceComparison& r : s.references)
      if (r.name == "layer_" + walls || r.name == "strip_" + walls)
        md << r.name << " RMS σ_yy " << num(r.rms_yy, 3) << ", W/|y| " << num(r.slope_below.slope_origin) << "; ";
    md << "simulation W/|y| " << pm(s.slope_below.slope_origin, s.slope_below.slope_origin_error)
       << ". Closest of the four: " << s.closest << ".\n";
  }
}

/// The theory fits of σ_yy below and above the force.
void theory_fits_section(std::ostringstream& md, const Analysis& a) {
  const Geometry& g = a.geometry;
  const StaticAnalysis& s = a.statics;
  const bool weighted = !s.rows.empty() && !s.rows.front().yy_error.empty();
  md << "\n## Theory fits of σ_yy (least squares; elastic = strip with " << walls_name(g.rough)
     << " walls, amplitude fitted; best = lowest reduced χ²)\n\n"
     << (weighted ? "Weighted by the ensemble's standard errors: reduced χ² is dimensionless (≈ 1 for a model within the errors)."
                  : "Unweighted (one realisation, no per-point errors): reduced χ² is the residual variance of σ_yy·l/f per degree of freedom [1].")
     << " Parameters: amplitude [1] (a fraction of the force), parabolic D [l] (s² = 2D|y|), hyperbolic c [1] and w [l] (peaks at x = ±c|y|).\n";
  if (s.has_fits_below) fits_section(md, s.fits_below, "below");
  if (s.has_fits_above) fits_section(md, s.fits_above, "above");
  for (const auto& n : s.notes) md << "\n- note: " << n;
}

/// The seeds and the per-realisation wave speeds.
void ensemble_section(std::ostringstream& md, const EnsembleInfo& e) {
  md << "\n## Ensemble\n\n" << e.seeds.size() << " realisations (seeds";
  for (long sd : e.seeds) md << " " << sd;
  md << "). Per-realisation results (mean ± standard error):\n\n| quantity | mean ± s.e. | std. dev. | n |\n| --- | --- | --- | --- |\n";
  for (auto [name, st] : {std::pair{"wave speed, envelope [m/s]", &e.speed_envelope}, {"wave speed, correlation [m/s]", &e.speed_correlation},
                          {"wave speed, event front [m/s]", &e.speed_front}})
    md << "| " << name << " | " << pm(st->mean, st->std_error) << " | " << num(st->std_dev) << " | " << st->n << " |\n";
}

/// The figures drawn beside the report, the files, and the summary.json keys.
void figures_and_files_section(std::ostringstream& md, const Analysis& a) {
  // The figures `granwave figures <analysis.h5> --out <this folder>/figures` draws (the README's
  // first command does): a person reads one page. Missing ones show as broken links, no harm.
  md << "\n## Figures\n\n(drawn by `granwave figures` into `figures/` beside this report)\n\n";
  std::vector<const char*> stems;
  if (a.has_statics) stems = {"fig3a_probes", "fig4a_profiles", "fig4b_width", "spectra"};
  if (a.dispersion) stems.insert(stems.end(), {"dispersion", "coherence"});
  for (const char* stem : stems)
    md << "![" << stem << "](figures/" << stem << ".png)\n\n*" << figure_caption(stem) << "*\n\n";
  md << "![Force chains of the reference packing](pictures/force_chains.png)\n\n"
        "![Contact force changes](pictures/force_changes.png)\n\n"
        "![Static sigma_yy response](pictures/static_sigma_yy.png)\n";
  md << "\n## Files\n\n- `analysis.h5`: /waves (per-probe spectra, arrivals, events), /statics (profiles, widths, peaks, "
        "symmetry), /elastic/<reference> (profiles, widths), /fits/{below,above}, /dispersion, /coherence, /depth_decay "
        "(with a wave field); every dataset has `units` and `description`.\n"
        "- `summary.json`: the numbers a script wants, documented below.\n- `report.md`: this report.\n\n";
  md << summary_docs();
}

}  // namespace

std::string report_markdown(const Analysis& a) {
  std::ostringstream md;
  header_section(md, a);
  geometry_section(md, a);
  if (a.waves) {
    arrivals_section(md, *a.waves, a.options);
    events_section(md, *a.waves, a.options);
  }
  if (a.dispersion) dispersion_section(md, *a.dispersion);
  if (a.has_statics) {
    static_section(md, a);
    references_section(md, a);
    theory_fits_section(md, a);
  }
  if (a.ensemble) ensemble_section(md, *a.ensemble);
  figures_and_files_section(md, a);
  return md.str();
}

std::string figure_caption(const std::string& stem) {
  static const std::pair<const char*, const char*> captions[] = {
      {"fig3a", "Fig. 3a: σ_yy(t) at the probes after the point force. Upper left, the propagation: the events A "
                "(first peak), B (relaxed level), A′ (reflected peak) and B′ (relaxed again) marked, the subscript "
                "naming the probe; lower left, the whole run on a log time axis, relaxing to equilibrium (dotted "
                "line); right, the static response σ_yy·l/f [1] of the run's analysis (colour range: the 99th "
                "percentile of its magnitude; grey: the wall rows, not measured), the probe cells as squares and "
                "the loaded grain as a white dot."},
      {"fig4a", "Fig. 4a: the static response σ_yy·l/f (left), σ_xx·l/f and σ_xy·l/f (right) [1] at several depths "
                "below the force (symbols; error bars for an ensemble: the standard error of the mean) and the "
                "elastic references with the run's walls (lines: layer solid, strip dashed)."},
      {"fig4b", "Fig. 4b: the width W (FWHM of the width model fitted to σ_yy, to −σ_yy above the force) against "
                "the distance |y| from the force, with the fitted slopes W = k|y| (dashed; error bars: the estimates' "
                "standard errors, docs/estimators.md), the elastic references' widths (grey; those with the other "
                "walls faint) and the paper's slopes (pale bands)."},
      {"spectra", "Waves at the probes. Top: the amplitude spectra of the probe response (Hann window; dotted: "
                  "the dominant peaks). Bottom: the arrival times against the distance from the force and the "
                  "fitted lines, of slope 1/c; the event front's speed is the one to quote."},
      {"dispersion", "Dispersion: the frequency ω/2π of the longitudinal (left, power of v_x) and the transverse (right, "
                     "v_y) branch against the wavenumber k along x over their band-averaged space-time power (grey, log "
                     "scale, three decades); points: the peaks of the resolved modes (error bars: the standard error over "
                     "the depth bands, or the realisations); lines: c_L k and c_T k of the packing's effective moduli (the "
                     "panel's own branch solid); dashed: the long-wavelength fit √(c²k² + ω₀²); dotted: the Ioffe–Regel "
                     "frequency (Q = π), where there is one; grey hollow points: the peaks past it (no longer a "
                     "propagating wave). Top axis: k w/π, w the bin width (1: the shortest wave the bins resolve)."},
      {"coherence", "Coherence: top, the coherent fraction F = Σ|⟨v⟩|² / Σ⟨|v|²⟩ over the realisations (with one run: "
                    "the part of a band's field that is its mean along x) against time at a few depths below the source "
                    "(bands: jackknife errors); bottom, the peak of the coherent v_y against depth and the fit "
                    "A₀ exp(−d/ℓ) (over √d for a point source), ℓ in the legend."}};
  for (const auto& [prefix, caption] : captions)
    if (stem.rfind(prefix, 0) == 0) return caption;
  return stem;
}

std::string width_estimate_lines(const StaticEstimates& e) {
  std::ostringstream out;
  const Estimate& b = e.width_slope_below;
  out << "width           W/|y| = " << pm(b.value, b.error) << " below the force, "
      << pm(e.width_slope_above.value, e.width_slope_above.error) << " above (" << e.method;
  if (e.realizations > 1) out << ", " << e.realizations << " realisations, bias " << num(-b.bias, 2) << " corrected";
  out << ")\n";
  if (e.width_convergence.size() > 1) {
    out << "convergence     W/|y| below from the first";
    for (const ConvergencePoint& p : e.width_convergence)
      out << " " << p.realizations << ": " << pm(p.estimate.value, p.estimate.error) << ";";
    out << (e.settled ? " settled\n" : " NOT settled (an earlier estimate is more than 2 errors away): add realisations\n");
  }
  return out.str();
}

std::string reference_lines(const StaticAnalysis& s, const StaticEstimates& e) {
  std::ostringstream out;
  for (const ReferenceComparison& r : s.references) {
    out << "elastic " << r.name << std::string(r.name.size() < 13 ? 13 - r.name.size() : 1, ' ') << "W/|y| = "
        << num(r.slope_below.slope_origin) << " (sampled FWHM " << num(r.fwhm_slope_below.slope_origin)
        << "), misfit of sigma_yy ";
    for (std::size_t k = 0; k < e.references.size(); ++k)
      if (e.references[k] == r.name) out << pm(e.misfit_yy[k].value, e.misfit_yy[k].error);
    out << (e.realizations > 1 ? " (noise removed)\n" : "\n");
  }
  return out.str();
}

}  // namespace granwave::analysis
