#include "io/analysis_file.h"

#include "core/errors.h"
#include "granwave_version.h"
#include "io/granwave_file.h"
#include "io/h5.h"

namespace granwave::io {

namespace {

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
  f.write("/estimates/rows/peak", p, "1", "the width model's peak of +-sigma_yy * l / f");
  f.write("/estimates/rows/peak_error", pe, "1", "its standard error");
  for (std::size_t r = 0; r < e.references.size(); ++r)
    for (auto [c, m] : {std::pair{"xx", &e.misfit_xx[r]}, {"yy", &e.misfit_yy[r]}, {"xy", &e.misfit_xy[r]}})
      write_estimate(f, "/estimates/misfit/" + e.references[r] + "/" + c, *m, "1",
                     std::string("||mean - ref|| / ||ref|| of sigma_") + c + " below the force, noise removed");
  for (auto [c, m] : {std::pair{"xx", &e.symmetry_xx}, {"yy", &e.symmetry_yy}, {"xy", &e.symmetry_xy}})
    write_estimate(f, std::string("/estimates/symmetry/") + c, *m, "1",
                   std::string("up-down symmetry of sigma_") + c + " pooled over the mirrored rows, noise removed");
  write_estimate(f, "/estimates/wall_shear", e.wall_shear, "1",
                 "fitted peak |sigma_xy| * l / f on the analysed row nearest the bottom wall (rough-wall strip shape)");
  f.attr("/estimates/wall_shear", "row_y_l", e.wall_row_y);
}

void write_waves(h5::File& f, const WavesContent& w) {
  const std::size_t P = w.distance.size(), D = w.dominant_count, K = w.frequency.size();
  f.write_matrix("/waves/probe_position", w.probe_position, P, 2, "l", "probe cells (x, y) relative to the force, y upward");
  f.write("/waves/distance", w.distance, "m", "distance of each probe from the force");
  f.write("/waves/arrival_envelope", w.arrival_envelope, "s", "first time the envelope of the analytic signal of d(sigma_yy)/dt reaches the fraction (attribute) of its maximum");
  f.attr("/waves/arrival_envelope", "fraction", w.envelope_fraction);
  f.write("/waves/arrival_correlation", w.arrival_correlation, "s", "arrival at the reference probe + lag of the cross-correlation of d(sigma_yy)/dt");
  f.attr("/waves/arrival_correlation", "reference_probe", w.reference_probe);
  f.write("/waves/correlation_coefficient", w.correlation_coefficient, "1", "normalised cross-correlation at the lag");
  f.write("/waves/arrival_front", w.arrival_front, "s", "front arrival of the event rules (probes/events.h rule 3)");
  f.write_matrix("/waves/dominant_frequency", w.dominant_frequency, P, D, "Hz", "largest spectral peaks of d(sigma_yy)/dt per probe, largest first (NaN: fewer)");
  f.write_matrix("/waves/dominant_amplitude", w.dominant_amplitude, P, D, "N/m", "amplitude of the sigma_yy spectrum at those peaks");
  f.write("/waves/spectrum/frequency", w.frequency, "Hz", "frequency axis of the one-sided amplitude spectra");
  f.write_matrix("/waves/spectrum/amplitude", w.amplitude, P, K, "N/m",
                 "amplitude spectrum of sigma_yy(t) - /waves/spectrum/final_value for t >= 0, window (attribute), per probe");
  f.attr("/waves/spectrum/amplitude", "window", w.window);
  f.write("/waves/spectrum/final_value", w.final_value, "N/m",
          "sigma_yy(t -> infinity) - sigma_yy before the force, subtracted before the spectrum; from (attribute baseline)");
  f.attr("/waves/spectrum/final_value", "baseline", w.baseline);
  for (auto [name, sp] : {std::pair{"envelope", &w.envelope}, {"correlation", &w.correlation}, {"front", &w.front}}) {
    const std::string g = std::string("/waves/speed/") + name;
    f.write_scalar(g + "/speed", sp->speed, "m/s", "wave speed, 1/slope of arrival time against distance");
    f.write_scalar(g + "/speed_error", sp->speed_error, "m/s", "standard error of the speed");
    f.write_scalar(g + "/delay", sp->delay, "s", "intercept of arrival time against distance");
  }
  f.write_matrix("/waves/events/offline_time", w.offline_time, P, 4, "s", "offline event times per probe, columns A, B, A', B' (NaN: not found)");
  f.write_matrix("/waves/events/stored_time", w.stored_time, P, 4, "s", "the run's /events times per probe, columns A, B, A', B' (NaN: none)");
  f.write_matrix("/waves/events/offline_value", w.offline_value, P, 4, "N/m", "offline event values (B, B': smoothed level)");
  f.write_matrix("/waves/events/stored_value", w.stored_value, P, 4, "N/m", "the run's event values");
  f.write("/waves/events/match", w.match, "1", "1 where offline and stored agree (both absent, or within the tolerance), per probe x {A, B, A', B'}");
  f.write_strings("/waves/events/kinds", w.event_kinds, "column order of the event tables");
  f.attr("/waves/events/match", "tolerance", w.event_tolerance);
}

/// /statics (rows, map, widths, symmetry) and /elastic/<reference>.
void write_statics(h5::File& f, const StaticsContent& s, const std::vector<ElasticReferenceContent>& elastic) {
  const std::size_t R = s.y.size(), N = s.x.size();
  f.write("/statics/x", s.x, "l", "column centroids relative to the force");
  f.write("/statics/y", s.y, "l", "heights of the analysed rows relative to the force (y < 0 below)");
  f.write_matrix("/statics/sigma_xx", s.sigma_xx, R, N, "1", "sigma_xx * l / f per row, compression positive");
  f.write_matrix("/statics/sigma_yy", s.sigma_yy, R, N, "1", "sigma_yy * l / f per row, compression positive");
  f.write_matrix("/statics/sigma_xy", s.sigma_xy, R, N, "1", "sigma_xy * l / f per row");
  if (!s.sigma_yy_error.empty()) {
    f.write_matrix("/statics/sigma_xx_error", s.sigma_xx_error, R, N, "1", "standard error of the ensemble mean");
    f.write_matrix("/statics/sigma_yy_error", s.sigma_yy_error, R, N, "1", "standard error of the ensemble mean");
    f.write_matrix("/statics/sigma_xy_error", s.sigma_xy_error, R, N, "1", "standard error of the ensemble mean");
  }
  f.write("/statics/map/y", s.map_y, "l", "every row of the static field, heights relative to the force");
  f.write_matrix("/statics/map/sigma_yy", s.map_sigma_yy, s.map_y.size(), N, "1",
                 "sigma_yy * l / f on /statics/map/y x /statics/x, compression positive; NaN in the rows outside the "
                 "elastic body (centre closer than wall_margin to a wall: wall grains, not a measurement)");
  f.attr("/statics/map/sigma_yy", "wall_margin_l", s.wall_margin);
  f.write("/statics/width", s.width, "l", "W(y): FWHM of the width model fitted to sigma_yy (to -sigma_yy above the force); NaN if unbounded");
  f.write("/statics/fwhm", s.fwhm, "l", "FWHM of the sampled sigma_yy (noise narrows it; not an estimate of the mean's width)");
  f.write("/statics/peaks", s.peaks, "1", "number of significant peaks of +-sigma_yy");
  f.write_scalar("/statics/width_slope_below", s.width_slope_below, "1", "W/|y| below the force, fit W = k|y|");
  f.write_scalar("/statics/width_slope_below_error", s.width_slope_below_error, "1", "its standard error");
  f.write_scalar("/statics/width_slope_above", s.width_slope_above, "1", "W/|y| above the force, fit W = k|y|");
  f.write_scalar("/statics/width_slope_above_error", s.width_slope_above_error, "1", "its standard error");
  f.write("/statics/symmetry/distance", s.symmetry_distance, "l", "|y| of the compared rows");
  f.write("/statics/symmetry/xx", s.symmetry_xx, "1", "||s(x,-|y|) + s(x,|y|)|| / ||s(x,-|y|)|| for sigma_xx (odd)");
  f.write("/statics/symmetry/yy", s.symmetry_yy, "1", "the same for sigma_yy (odd)");
  f.write("/statics/symmetry/xy", s.symmetry_xy, "1", "||s(x,-|y|) - s(x,|y|)|| / ||s(x,-|y|)|| for sigma_xy (even)");

  for (const ElasticReferenceContent& r : elastic) {
    const std::string g = "/elastic/" + r.name;
    f.write(g + "/y", r.y, "l", "rows where the reference was evaluated (heights relative to the force)");
    f.write_matrix(g + "/sigma_xx", r.sigma_xx, r.y.size(), N, "1", "elastic sigma_xx per unit force on /statics/x");
    f.write_matrix(g + "/sigma_yy", r.sigma_yy, r.y.size(), N, "1", "elastic sigma_yy per unit force on /statics/x");
    f.write_matrix(g + "/sigma_xy", r.sigma_xy, r.y.size(), N, "1", "elastic sigma_xy per unit force on /statics/x");
    f.write(g + "/fwhm", r.fwhm, "l", "FWHM of the sampled +-sigma_yy per row (exact: no noise)");
    f.write(g + "/width", r.width, "l", "FWHM of the width model fitted to +-sigma_yy per row, as the simulation's");
    f.write_scalar(g + "/width_slope_below", r.width_slope_below, "1", "W/|y| below the force of the fitted widths");
    f.write_scalar(g + "/fwhm_slope_below", r.fwhm_slope_below, "1", "W/|y| below the force of the sampled FWHM");
    f.write_scalar(g + "/rms_yy", r.rms_yy, "1", "||sim - ref|| / ||ref|| of sigma_yy below the force");
    f.attr(g, "height_l", r.height);
    f.attr(g, "force_height_l", r.force_height);
    f.attr(g, "nu", r.nu);
    f.attr(g, "load_width_l", r.load_width);
  }
}

/// /fits/{below,above}: the theory fits per row and jointly.
void write_fits(h5::File& f, const std::string& side, const FitsContent& c) {
  const std::string g = "/fits/" + side;
  f.write(g + "/y", c.y, "l", "row heights");
  f.write(g + "/reduced_chi2_elastic", c.reduced_chi2_elastic, "1", "reduced chi^2 of the elastic (strip) fit per row");
  f.write(g + "/reduced_chi2_parabolic", c.reduced_chi2_parabolic, "1", "reduced chi^2 of the parabolic fit per row");
  f.write(g + "/reduced_chi2_hyperbolic", c.reduced_chi2_hyperbolic, "1", "reduced chi^2 of the hyperbolic fit per row");
  f.write(g + "/parabolic_D", c.parabolic_D, "l", "parabolic diffusion length D (s^2 = 2 D |y|) per row");
  f.write(g + "/parabolic_amplitude", c.parabolic_amplitude, "1", "parabolic amplitude (fraction of f) per row");
  f.write(g + "/hyperbolic_c", c.hyperbolic_c, "1", "hyperbolic slope c of the characteristics per row");
  f.write(g + "/hyperbolic_w", c.hyperbolic_w, "l", "hyperbolic peak width per row");
  f.write(g + "/elastic_amplitude", c.elastic_amplitude, "1", "elastic amplitude (fraction of f) per row");
  f.write_strings(g + "/best", c.best, "model with the lowest reduced chi^2 per row");
  f.attr(g, "best_joint", c.best_joint);
  f.attr(g, "joint_reduced_chi2_elastic", c.joint_reduced_chi2_elastic);
  f.attr(g, "joint_reduced_chi2_parabolic", c.joint_reduced_chi2_parabolic);
  f.attr(g, "joint_reduced_chi2_hyperbolic", c.joint_reduced_chi2_hyperbolic);
}

void write_branch(h5::File& f, const std::string& g, const BranchContent& b, std::size_t nk) {
  f.write(g + "/mode", b.mode, "1", "m: k = 2 pi m / L_x along the periodic x");
  f.write(g + "/k", b.k, "rad/m", "wavenumber 2 pi m / L_x");
  f.write(g + "/omega", b.omega, "rad/s", "peak of the band-averaged power of the branch's velocity component at k, refined below the bin (NaN: not resolved)");
  f.write(g + "/omega_error", b.omega_error, "rad/s", "standard error: scatter of the bands' (one run) or the realisations' peaks, with the refinement's resolution");
  f.write(g + "/width", b.width, "rad/s", "Gamma: full width at half maximum of the power peak, the window's own width removed in quadrature");
  f.write(g + "/width_error", b.width_error, "rad/s", "its standard error");
  f.write(g + "/q", b.q, "1", "quality factor omega / Gamma");
  f.write(g + "/phase_velocity", b.phase_velocity, "m/s", "omega / k");
  f.write(g + "/group_velocity", b.group_velocity, "m/s", "d omega / dk, centred differences over the resolved modes");
  f.write(g + "/attenuation_length", b.attenuation_length, "m", "2 v_g / Gamma: the coherent amplitude falls by e over it");
  f.write(g + "/resolved", b.resolved, "1", "1 where a peak stands above the prominence threshold");
  f.attr(g, "long_wavelength_speed", b.long_wavelength_speed);
  f.attr(g, "long_wavelength_speed_error", b.long_wavelength_speed_error);
  f.attr(g, "cutoff", b.cutoff);
  f.attr(g, "cutoff_error", b.cutoff_error);
  f.attr(g, "ioffe_regel", b.ioffe_regel);
  f.attr(g, "last_resolved_mode", b.last_resolved_mode);
  f.attr(g, "unit", std::string("long_wavelength_speed(_error) m/s (fit omega^2 = c^2 k^2 + cutoff^2), cutoff(_error) rad/s, "
                                  "ioffe_regel rad/s (Q = pi; NaN: none), last_resolved_mode 1"));
  std::vector<std::string> along;
  for (const char* n : {"/mode", "/omega", "/omega_error", "/width", "/width_error", "/q", "/phase_velocity",
                        "/group_velocity", "/attenuation_length", "/resolved"})
    along.push_back(g + n);
  if (b.k.size() == nk || nk == 0) f.attach_scale(g + "/k", along, 0);
}

/// /dispersion, /coherence, /depth_decay (docs/formats.md).
void write_dispersion(h5::File& f, const DispersionContent& d) {
  write_branch(f, "/dispersion/longitudinal", d.longitudinal, 0);
  write_branch(f, "/dispersion/transverse", d.transverse, 0);
  f.write("/dispersion/k", d.k, "rad/m", "wavenumbers of the power maps, m = 0 ... M");
  f.write("/dispersion/omega", d.omega, "rad/s", "angular frequencies of the power maps, 0 ... Nyquist of the zero-padded transform");
  f.write_matrix("/dispersion/power_l", d.power_l, d.k.size(), d.omega.size(), "m^2/s^2",
                 "|FFT over x and t|^2 of v_x (Hann window in t), averaged over the bands used: the longitudinal branch");
  f.write_matrix("/dispersion/power_t", d.power_t, d.k.size(), d.omega.size(), "m^2/s^2",
                 "the same of v_y: the transverse branch");
  f.attach_scale("/dispersion/k", {"/dispersion/power_l", "/dispersion/power_t"}, 0);
  f.attach_scale("/dispersion/omega", {"/dispersion/power_l", "/dispersion/power_t"}, 1);
  f.attr("/dispersion", "resolution", d.resolution);
  f.attr("/dispersion", "record", d.record);
  f.attr("/dispersion", "bands", d.bands);
  f.attr("/dispersion", "realizations", d.realizations);
  f.attr("/dispersion", "moduli_c_l", d.moduli_c_l);
  f.attr("/dispersion", "moduli_c_t", d.moduli_c_t);
  f.attr("/dispersion", "source", d.source);
  f.attr("/dispersion", "bin_m", d.bin);
  f.attr("/dispersion", "lx_m", d.lx);
  f.attr("/dispersion", "unit", std::string("resolution rad/s (2 pi / record), record s, bands 1, realizations 1, "
                                             "moduli_c_l and moduli_c_t m/s (sqrt((B+G)/rho), sqrt(G/rho) of the stiffness matrix), bin_m m, lx_m m"));
  const std::size_t ny = d.coherence_y.size(), nt = d.coherence_time.size();
  f.write("/coherence/time", d.coherence_time, "s", "sample times");
  f.write("/coherence/y", d.coherence_y, "m", "band centres relative to the source, y upward");
  f.write_matrix("/coherence/fraction", d.coherence_fraction, ny, nt, "1",
                 "coherent fraction of the velocity field: sum over cells of |<v>|^2 (bias-corrected) / sum of <|v|^2>");
  f.write_matrix("/coherence/error", d.coherence_error, ny, nt, "1", "its jackknife error over realisations (0 for one run)");
  f.attach_scale("/coherence/y", {"/coherence/fraction", "/coherence/error"}, 0);
  f.attach_scale("/coherence/time", {"/coherence/fraction", "/coherence/error"}, 1);
  f.attr("/coherence", "kind", d.coherence_kind);
  f.attr("/coherence", "realizations", d.coherence_realizations);
  f.write("/depth_decay/depth", d.decay_depth, "m", "depth below the source of each band");
  f.write("/depth_decay/amplitude", d.decay_amplitude, "m/s", "peak over time of the coherent |v_y| of the band");
  f.attach_scale("/depth_decay/depth", {"/depth_decay/amplitude"}, 0);
  f.attr("/depth_decay", "length", d.decay_length);
  f.attr("/depth_decay", "length_error", d.decay_length_error);
  f.attr("/depth_decay", "geometry", d.decay_geometry);
  f.attr("/depth_decay", "unit", std::string("length and length_error m: the fit A0 exp(-d / length) (plane) or A0 exp(-d / length) / sqrt(d) (cylindrical)"));
}

// Dimension scales (xarray and h5netcdf label the axes with them), only where every axis of a
// dataset gets one (h5netcdf refuses a dataset with some axes labelled and some not): the rows
// of /statics along its y and across its x, the map along its own y, and the per-row tables of
// /estimates/rows, /fits/* and /elastic/* along their y.
void attach_axes(h5::File& f, const AnalysisContent& c) {
  std::vector<std::string> fields;
  for (const char* k : {"sigma_xx", "sigma_yy", "sigma_xy"}) {
    fields.push_back(std::string("/statics/") + k);
    if (!c.statics.sigma_yy_error.empty()) fields.push_back(std::string("/statics/") + k + "_error");
  }
  std::vector<std::string> rows = fields;
  for (const char* k : {"/statics/width", "/statics/fwhm", "/statics/peaks"}) rows.push_back(k);
  f.attach_scale("/statics/y", rows, 0);
  fields.push_back("/statics/map/sigma_yy");
  f.attach_scale("/statics/x", fields, 1);
  f.attach_scale("/statics/map/y", {"/statics/map/sigma_yy"}, 0);
  const std::vector<std::string> names = f.dataset_names();
  std::vector<std::string> groups{"/estimates/rows/", "/fits/below/", "/fits/above/"};
  for (const ElasticReferenceContent& r : c.elastic) groups.push_back("/elastic/" + r.name + "/");
  for (const std::string& g : groups) {
    if (!f.exists(g + "y")) continue;
    std::vector<std::string> along;  // the 1D datasets of the group: one value per row
    for (const std::string& name : names)
      if (name.rfind(g, 0) == 0 && name != g + "y" && name.find('/', g.size()) == std::string::npos &&
          f.shape(name).size() == 1)
        along.push_back(name);
    f.attach_scale(g + "y", along, 0);
  }
}

}  // namespace

void write_analysis_h5(const std::string& path, const AnalysisContent& c) {
  h5::File f = h5::File::create(path);
  f.attr("/", "granwave_version", std::string(GRANWAVE_VERSION));
  f.attr("/", "git_hash", std::string(GRANWAVE_GIT_HASH));
  f.attr("/", "kind", c.kind);
  f.attr("/", "source", c.source);
  f.attr("/", "scene_name", c.scene_name);
  f.attr("/", "scene", c.scene_text);
  f.attr("/", "seed", c.seed);
  for (const auto& [name, value] : c.attributes) f.attr("/", name, value);
  f.attr("/", "description", std::string("granwave analyze/green: waves, static response, elastic references, theory fits; "
                                         "x, y in units of the cell l from the force, y upward; stresses per unit force sigma * l / f, dimensionless (unit 1); l = /geometry@cell"));
  f.ensure_group("/geometry");
  f.attr("/geometry", "cell", c.cell);
  f.attr("/", "position_frame", force_frame("/geometry@cell"));
  f.attr("/geometry", "lx_l", c.lx);
  f.attr("/geometry", "force_height_l", c.force_height);
  f.attr("/geometry", "strip_height_l", c.strip_height);
  f.attr("/geometry", "nu", c.nu);
  f.attr("/geometry", "walls", c.walls);
  f.attr("/geometry", "force", c.force);
  if (c.waves) write_waves(f, *c.waves);
  if (c.dispersion) write_dispersion(f, *c.dispersion);
  if (c.has_statics) {
    write_statics(f, c.statics, c.elastic);
    write_estimates(f, c.estimates);
    if (c.fits_below) write_fits(f, "below", *c.fits_below);
    if (c.fits_above) write_fits(f, "above", *c.fits_above);
    attach_axes(f, c);
  }
  f.commit();
}

AnalysisContent read_analysis_h5(const std::string& path) {
  const h5::File f = h5::File::open(path);
  if (!f.exists("/statics/x"))
    throw InputError(path + (f.exists("/dispersion") ? ": a wave-only analysis (of a row-source or pulsed run): it has no "
                                                       "static response (/statics) to read"
                                                     : ": not an analysis.h5 (no /statics/x)"));
  AnalysisContent c;
  StaticsContent& s = c.statics;
  s.x = f.read_doubles("/statics/x");
  s.y = f.read_doubles("/statics/y");
  for (auto [name, dst] : {std::pair{"/statics/sigma_xx", &s.sigma_xx}, {"/statics/sigma_yy", &s.sigma_yy},
                           {"/statics/sigma_xy", &s.sigma_xy}}) {
    *dst = f.read_doubles(name);
    if (dst->size() != s.x.size() * s.y.size())
      throw InputError(path + ": " + name + " does not hold /statics/y x /statics/x values");
  }
  s.width_slope_below = f.read_scalar("/statics/width_slope_below");
  s.width_slope_below_error = f.read_scalar("/statics/width_slope_below_error");
  s.width_slope_above = f.read_scalar("/statics/width_slope_above");
  s.width_slope_above_error = f.read_scalar("/statics/width_slope_above_error");
  if (f.exists("/waves/speed")) {
    WavesContent& w = c.waves.emplace();
    for (auto [name, sp] : {std::pair{"envelope", &w.envelope}, {"correlation", &w.correlation}, {"front", &w.front}}) {
      const std::string g = std::string("/waves/speed/") + name;
      sp->speed = f.read_scalar(g + "/speed");
      sp->speed_error = f.read_scalar(g + "/speed_error");
      sp->delay = f.read_scalar(g + "/delay");
    }
  }
  return c;
}

}  // namespace granwave::io
