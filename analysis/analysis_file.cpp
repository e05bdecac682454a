#include "analysis/analysis_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "analysis/report.h"
#include "analysis/summary.h"
#include "granwave_version.h"
#include "io/h5.h"
#include "io/text_file.h"
#include "io/folder_lock.h"
#include "io/result_set.h"
#include "io/xdmf.h"
#include "core/errors.h"

namespace granwave::analysis {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::vector<double> flatten(const std::vector<std::vector<double>>& rows) {
  std::vector<double> out;
  for (const auto& r : rows) out.insert(out.end(), r.begin(), r.end());
  return out;
}

/// One estimate as a group of scalars: value, error, plain, bias (docs/estimators.md).
void write_estimate(h5::File& f, const std::string& g, const Estimate& e, const std::string& units,
                    const std::string& description) {
  f.write_scalar(g + "/value", e.value, units, description + " (jackknife bias-corrected; one run: the plain value)");
  f.write_scalar(g + "/error", e.error, units, "its standard error (jackknife over realisations; one run: the fit's)");
  f.write_scalar(g + "/plain", e.plain, units, "the statistic of the mean field, uncorrected");
  f.write_scalar(g + "/bias", e.bias, units, "the jackknife's bias estimate of plain (plain - value)");
  f.attr(g, "realizations", e.realizations);
}

void write_estimates(h5::File& f, const StaticEstimates& e) {
  write_estimate(f, "/estimates/width_slope_below", e.width_slope_below, "1", "W/|y| below the force");
  f.attr("/estimates", "method", e.method);
  f.attr("/estimates", "realizations", e.realizations);
  write_estimate(f, "/estimates/width_slope_above", e.width_slope_above, "1", "W/|y| above the force");
  std::vector<double> ck, cv, ce;
  for (const ConvergencePoint& p : e.width_convergence)
    ck.push_back(static_cast<double>(p.realizations)), cv.push_back(p.estimate.value), ce.push_back(p.estimate.error);
  f.write("/estimates/width_convergence/realizations", ck, "1", "the first k realisations (k/4, k/2, k)");
  f.write("/estimates/width_convergence/value", cv, "1", "W/|y| below the force from them");
  f.write("/estimates/width_convergence/error", ce, "1", "its standard error");
  std::vector<double> w, we, p, pe;
  for (std::size_t r = 0; r < e.row_y.size(); ++r)
    w.push_back(e.row_width[r].value), we.push_back(e.row_width[r].error), p.push_back(e.row_peak[r].value),
        pe.push_back(e.row_peak[r].error);
  f.write("/estimates/rows/y", e.row_y, "l", "heights of the rows relative to the force");
  f.write("/estimates/rows/width", w, "l", "W(y), the width model's FWHM");
  f.write("/estimates/rows/width_error", we, "l", "its standard error");
  f.write("/estimates/rows/peak", p, "1/l", "the width model's peak of +-sigma_yy * l / f");
  f.write("/estimates/rows/peak_error", pe, "1/l", "its standard error");
  for (std::size_t r = 0; r < e.references.size(); ++r)
    for (auto [c, m] : {std::pair{"xx", &e.misfit_xx[r]}, {"yy", &e.misfit_yy[r]}, {"xy", &e.misfit_xy[r]}})
      write_estimate(f, "/estimates/misfit/" + e.references[r] + "/" + c, *m, "1",
                     std::string("||mean - ref|| / ||ref|| of sigma_") + c + " below the force, noise removed");
  for (auto [c, m] : {std::pair{"xx", &e.symmetry_xx}, {"yy", &e.symmetry_yy}, {"xy", &e.symmetry_xy}})
    write_estimate(f, std::string("/estimates/symmetry/") + c, *m, "1",
                   std::string("up-down symmetry of sigma_") + c + " pooled over the mirrored rows, noise removed");
  write_estimate(f, "/estimates/wall_shear", e.wall_shear, "1/l",
                 "fitted peak |sigma_xy| * l / f on the analysed row nearest the bottom wall (rough-wall strip shape)");
  f.attr("/estimates/wall_shear", "row_y_l", e.wall_row_y);
}

/// /statics (rows, map, widths, symmetry) and /elastic/<reference>.
void write_statics(h5::File& f, const Analysis& a) {
  const StaticAnalysis& s = a.statics;
  const std::size_t R = s.rows.size(), N = s.x.size();
  std::vector<double> ry, w, fw, pk;
  std::vector<std::vector<double>> xx, yy, xy, exx, eyy, exy;
  for (const RowProfile& r : s.rows) {
    ry.push_back(r.y);
    w.push_back(r.fwhm.width);
    fw.push_back(r.width.width);
    pk.push_back(r.peaks);
    xx.push_back(r.xx), yy.push_back(r.yy), xy.push_back(r.xy);
    if (!r.yy_error.empty()) exx.push_back(r.xx_error), eyy.push_back(r.yy_error), exy.push_back(r.xy_error);
  }
  f.write("/statics/x", s.x, "l", "column centroids relative to the force");
  f.write("/statics/y", ry, "l", "heights of the analysed rows relative to the force (y < 0 below)");
  f.write_matrix("/statics/sigma_xx", flatten(xx), R, N, "1/l", "sigma_xx * l / f per row, compression positive");
  f.write_matrix("/statics/sigma_yy", flatten(yy), R, N, "1/l", "sigma_yy * l / f per row, compression positive");
  f.write_matrix("/statics/sigma_xy", flatten(xy), R, N, "1/l", "sigma_xy * l / f per row");
  if (!eyy.empty()) {
    f.write_matrix("/statics/sigma_xx_error", flatten(exx), R, N, "1/l", "standard error of the ensemble mean");
    f.write_matrix("/statics/sigma_yy_error", flatten(eyy), R, N, "1/l", "standard error of the ensemble mean");
    f.write_matrix("/statics/sigma_xy_error", flatten(exy), R, N, "1/l", "standard error of the ensemble mean");
  }
  f.write("/statics/map/y", s.map_y, "l", "every row of the static field, heights relative to the force");
  f.write_matrix("/statics/map/sigma_yy", s.map_yy, s.map_y.size(), N, "1/l",
                 "sigma_yy * l / f on /statics/map/y x /statics/x, compression positive; NaN in the rows outside the "
                 "elastic body (centre closer than wall_margin to a wall: wall grains, not a measurement)");
  f.attr("/statics/map/sigma_yy", "wall_margin_l", a.options.wall_margin);
  f.write("/statics/width", fw, "l", "W(y): FWHM of the width model fitted to sigma_yy (to -sigma_yy above the force); NaN if unbounded");
  f.write("/statics/fwhm", w, "l", "FWHM of the sampled sigma_yy (noise narrows it; not an estimate of the mean's width)");
  f.write("/statics/peaks", pk, "1", "number of significant peaks of +-sigma_yy");
  f.write_scalar("/statics/width_slope_below", s.slope_below.slope_origin, "1", "W/|y| below the force, fit W = k|y|");
  f.write_scalar("/statics/width_slope_below_error", s.slope_below.slope_origin_error, "1", "its standard error");
  f.write_scalar("/statics/width_slope_above", s.slope_above.slope_origin, "1", "W/|y| above the force, fit W = k|y|");
  f.write_scalar("/statics/width_slope_above_error", s.slope_above.slope_origin_error, "1", "its standard error");
  std::vector<double> sd, sx, sy, sxy;
  for (const SymmetryAt& m : s.symmetry) sd.push_back(m.distance), sx.push_back(m.xx), sy.push_back(m.yy), sxy.push_back(m.xy);
  f.write("/statics/symmetry/distance", sd, "l", "|y| of the compared rows");
  f.write("/statics/symmetry/xx", sx, "1", "||s(x,-|y|) + s(x,|y|)|| / ||s(x,-|y|)|| for sigma_xx (odd)");
  f.write("/statics/symmetry/yy", sy, "1", "the same for sigma_yy (odd)");
  f.write("/statics/symmetry/xy", sxy, "1", "||s(x,-|y|) - s(x,|y|)|| / ||s(x,-|y|)|| for sigma_xy (even)");

  for (const ReferenceComparison& r : s.references) {
    const std::string g = "/elastic/" + r.name;
    f.write(g + "/y", r.y, "l", "rows where the reference was evaluated (heights relative to the force)");
    f.write_matrix(g + "/sigma_xx", flatten(r.xx), r.y.size(), N, "1/l", "elastic sigma_xx per unit force on /statics/x");
    f.write_matrix(g + "/sigma_yy", flatten(r.yy), r.y.size(), N, "1/l", "elastic sigma_yy per unit force on /statics/x");
    f.write_matrix(g + "/sigma_xy", flatten(r.xy), r.y.size(), N, "1/l", "elastic sigma_xy per unit force on /statics/x");
    f.write(g + "/fwhm", r.fwhm, "l", "FWHM of the sampled +-sigma_yy per row (exact: no noise)");
    f.write(g + "/width", r.width, "l", "FWHM of the width model fitted to +-sigma_yy per row, as the simulation's");
    f.write_scalar(g + "/width_slope_below", r.slope_below.slope_origin, "1", "W/|y| below the force of the fitted widths");
    f.write_scalar(g + "/fwhm_slope_below", r.fwhm_slope_below.slope_origin, "1", "W/|y| below the force of the sampled FWHM");
    f.write_scalar(g + "/rms_yy", r.rms_yy, "1", "||sim - ref|| / ||ref|| of sigma_yy below the force");
    f.attr(g, "height_l", r.problem.height);
    f.attr(g, "force_height_l", r.problem.resolved_force_height());
    f.attr(g, "nu", r.problem.nu);
    f.attr(g, "load_width_l", r.problem.load_width);
  }
}

/// /fits/{below,above}: the theory fits per row and jointly.
void write_fits(h5::File& f, const StaticAnalysis& s) {

  for (auto [side, has, c] : {std::tuple{"below", s.has_fits_below, &s.fits_below}, {"above", s.has_fits_above, &s.fits_above}}) {
    if (!has) continue;
    const std::string g = std::string("/fits/") + side;
    std::vector<double> y, ce, cp, ch, pa, pd, hc, hw, ea;
    std::vector<std::string> best;
    for (const auto& h : c->heights) {
      y.push_back(h.y);
      ce.push_back(h.elastic.reduced_chi2), cp.push_back(h.parabolic.reduced_chi2), ch.push_back(h.hyperbolic.reduced_chi2);
      pd.push_back(h.parabolic.param("D"));
      pa.push_back(h.parabolic.amplitude);
      hc.push_back(h.hyperbolic.param("c"));
      hw.push_back(h.hyperbolic.param("w"));
      ea.push_back(h.elastic.amplitude);
      best.push_back(to_string(h.best));
    }
    f.write(g + "/y", y, "l", "row heights");
    f.write(g + "/reduced_chi2_elastic", ce, "1", "reduced chi^2 of the elastic (strip) fit per row");
    f.write(g + "/reduced_chi2_parabolic", cp, "1", "reduced chi^2 of the parabolic fit per row");
    f.write(g + "/reduced_chi2_hyperbolic", ch, "1", "reduced chi^2 of the hyperbolic fit per row");
    f.write(g + "/parabolic_D", pd, "l", "parabolic diffusion length D (s^2 = 2 D |y|) per row");
    f.write(g + "/parabolic_amplitude", pa, "1", "parabolic amplitude (fraction of f) per row");
    f.write(g + "/hyperbolic_c", hc, "1", "hyperbolic slope c of the characteristics per row");
    f.write(g + "/hyperbolic_w", hw, "l", "hyperbolic peak width per row");
    f.write(g + "/elastic_amplitude", ea, "1", "elastic amplitude (fraction of f) per row");
    f.write_variable_strings(g + "/best", best, "1", "model with the lowest reduced chi^2 per row");
    f.attr(g, "best_joint", std::string(to_string(c->best)));
    f.attr(g, "joint_reduced_chi2_elastic", c->elastic.reduced_chi2);
    f.attr(g, "joint_reduced_chi2_parabolic", c->parabolic.reduced_chi2);
    f.attr(g, "joint_reduced_chi2_hyperbolic", c->hyperbolic.reduced_chi2);
  }
}

void write_h5(const Analysis& a, const std::string& path) {
  h5::File f = h5::File::create(path);
  f.attr("/", "granwave_version", std::string(GRANWAVE_VERSION));
  f.attr("/", "git_hash", std::string(GRANWAVE_GIT_HASH));
  f.attr("/", "kind", a.kind);
  f.attr("/", "source", a.info.path);
  f.attr("/", "scene_name", a.info.scene_name);
  f.attr("/", "scene", a.info.scene_text);
  f.attr("/", "seed", a.info.seed);
  for (const auto& [name, value] : a.attributes) f.attr("/", name, value);
  f.attr("/", "description", std::string("granwave analyze/green: waves, static response, elastic references, theory fits; "
                                         "x, y in units of the cell l from the force, y upward; stresses per unit force in 1/l"));
  f.ensure_group("/geometry");
  f.attr("/geometry", "cell", a.info.cell);
  f.attr("/geometry", "lx_l", a.geometry.lx);
  f.attr("/geometry", "force_height_l", a.geometry.force_height);
  f.attr("/geometry", "strip_height_l", a.geometry.strip_height);
  f.attr("/geometry", "nu", a.geometry.nu);
  f.attr("/geometry", "walls", std::string(walls_name(a.geometry.rough)));
  f.attr("/geometry", "force", a.info.force());

  if (a.waves && !a.waves->probes.empty()) {
    const WaveAnalysis& w = *a.waves;
    const std::size_t P = w.probes.size();
    std::vector<double> pos, dist, te, tc, cc, tf, dom_f, dom_a, ev_off, ev_st, ev_off_v, ev_st_v, final_value;
    bool all_static = true, any_static = false;
    std::vector<std::uint8_t> match;
    const std::size_t D = a.options.dominant_count;
    std::size_t K = 0;
    for (const ProbeWaves& p : w.probes) K = std::max(K, p.spectrum.frequency.size());
    std::vector<double> freq, amp(P * K, kNan);
    for (std::size_t i = 0; i < P; ++i) {
      const ProbeWaves& p = w.probes[i];
      pos.push_back(p.x), pos.push_back(p.y);
      dist.push_back(p.distance);
      te.push_back(p.arrival_envelope);
      tc.push_back(p.arrival_correlation);
      cc.push_back(p.correlation_coefficient);
      tf.push_back(p.arrival_front);
      final_value.push_back(p.final_value);
      all_static = all_static && p.final_from_static;
      any_static = any_static || p.final_from_static;
      for (std::size_t k = 0; k < D; ++k) {
        dom_f.push_back(k < p.dominant.size() ? p.dominant[k].frequency : kNan);
        dom_a.push_back(k < p.dominant.size() ? p.dominant[k].amplitude : kNan);
      }
      if (p.spectrum.frequency.size() == K && freq.empty()) freq = p.spectrum.frequency;
      std::copy(p.spectrum.amplitude.begin(), p.spectrum.amplitude.end(), amp.begin() + long(i * K));
      for (const EventCheck& c : p.checks) {
        ev_off.push_back(c.offline_time);
        ev_st.push_back(c.stored_time);
        ev_off_v.push_back(c.offline_value);
        ev_st_v.push_back(c.stored_value);
        match.push_back(c.match ? 1 : 0);
      }
    }
    f.write_matrix("/waves/probe_position", pos, P, 2, "l", "probe cells (x, y) relative to the force, y upward");
    f.write("/waves/distance", dist, "m", "distance of each probe from the force");
    f.write("/waves/arrival_envelope", te, "s", "first time the envelope of the analytic signal of d(sigma_yy)/dt reaches the fraction (attribute) of its maximum");
    f.attr("/waves/arrival_envelope", "fraction", a.options.envelope_fraction);
    f.write("/waves/arrival_correlation", tc, "s", "arrival at the reference probe + lag of the cross-correlation of d(sigma_yy)/dt");
    f.attr("/waves/arrival_correlation", "reference_probe", static_cast<long>(w.reference_probe));
    f.write("/waves/correlation_coefficient", cc, "1", "normalised cross-correlation at the lag");
    f.write("/waves/arrival_front", tf, "s", "front arrival of the event rules (probes/events.h rule 3)");
    f.write_matrix("/waves/dominant_frequency", dom_f, P, D, "Hz", "largest spectral peaks of d(sigma_yy)/dt per probe, largest first (NaN: fewer)");
    f.write_matrix("/waves/dominant_amplitude", dom_a, P, D, "N/m", "amplitude of the sigma_yy spectrum at those peaks");
    f.write("/waves/spectrum/frequency", freq, "Hz", "frequency axis of the one-sided amplitude spectra");
    f.write_matrix("/waves/spectrum/amplitude", amp, P, K, "N/m",
                   "amplitude spectrum of sigma_yy(t) - /waves/spectrum/final_value for t >= 0, window (attribute), per probe");
    f.attr("/waves/spectrum/amplitude", "window", std::string(a.options.window == SpectralWindow::hann ? "hann" : "other"));
    f.write("/waves/spectrum/final_value", final_value, "N/m",
            "sigma_yy(t -> infinity) - sigma_yy before the force, subtracted before the spectrum; from (attribute baseline)");
    f.attr("/waves/spectrum/final_value", "baseline",
           std::string(all_static ? "the run's /static field at the probe cell: the static solve's final state for hybrid "
                                    "runs (their record stops at B'), the last state for dynamic ones"
                       : any_static ? "per probe: the run's /static field at the probe cell where the grid has it, else "
                                      "the mean of the last tenth of the series"
                                    : "the mean of the last tenth of the series (the run has no /static field at the probes)"));
    for (auto [name, sp] : {std::pair{"envelope", &w.envelope}, {"correlation", &w.correlation}, {"front", &w.front}}) {
      const std::string g = std::string("/waves/speed/") + name;
      f.write_scalar(g + "/speed", sp->speed, "m/s", "wave speed, 1/slope of arrival time against distance");
      f.write_scalar(g + "/speed_error", sp->speed_error, "m/s", "standard error of the speed");
      f.write_scalar(g + "/delay", sp->delay, "s", "intercept of arrival time against distance");
    }
    f.write_matrix("/waves/events/offline_time", ev_off, P, 4, "s", "offline event times per probe, columns A, B, A', B' (NaN: not found)");
    f.write_matrix("/waves/events/stored_time", ev_st, P, 4, "s", "the run's /events times per probe, columns A, B, A', B' (NaN: none)");
    f.write_matrix("/waves/events/offline_value", ev_off_v, P, 4, "N/m", "offline event values (B, B': smoothed level)");
    f.write_matrix("/waves/events/stored_value", ev_st_v, P, 4, "N/m", "the run's event values");
    f.write("/waves/events/match", match, "1", "1 where offline and stored agree (both absent, or within the tolerance), per probe x {A, B, A', B'}");
    f.write_variable_strings("/waves/events/kinds", kEventKinds, "1", "column order of the event tables");
    f.attr("/waves/events/match", "tolerance", a.options.event_tolerance * w.dt);
  }

  write_statics(f, a);
  write_estimates(f, a.estimates);
  write_fits(f, a.statics);
  f.commit();
}

void write_text(const std::string& path, const std::string& text) {
  io::TextFile out(path);
  out.write(text);
  out.commit();
}

}  // namespace

std::vector<std::string> write_analysis(const Analysis& a, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the folder: " + ec.message());
  const io::FolderLock lock(dir, "analyze");  // the command's own, if it took it first
  const std::string h5 = dir + "/analysis.h5", js = dir + "/summary.json", md = dir + "/report.md";
  // One result set: the four files reach their final names together or not at all.
  io::ResultSet set(dir);
  const std::string staged = set.stage(h5);
  write_h5(a, staged);
  // ParaView opens the profiles and the elastic references through analysis.xdmf (it points into analysis.h5).
  io::write_analysis_xdmf(staged, set.stage(dir + "/analysis.xdmf"), "analysis.h5");
  write_text(set.stage(js), summary_text(a));
  write_text(set.stage(md), report_markdown(a));
  set.commit();
  return {h5, js, md};
}

}  // namespace granwave::analysis
