#pragma once
/// analysis.h5 (`granwave analyze`, `granwave green`; DESIGN §5): its layout, its one writer and its
/// one reader. The file's model is the content below, plain arrays and numbers, which the analysis
/// fills from its results (analysis/analysis_file.cpp) and the readers take back. x, y in units of
/// the cell l from the force, y upward; stresses per unit force σ·l/f [1]; every dataset carries
/// `unit` and `description`.
///
///   /                 attrs: granwave_version, git_hash, kind (run | ensemble), source, scene_name,
///                            scene, seed, the extra text attributes, description
///   /geometry         attrs: cell [m], lx_l, force_height_l, strip_height_l [l], nu, walls, force [N]
///   /waves/...        per probe: probe_position (P, 2) [l], distance [m], arrival_* [s],
///                     correlation_coefficient, dominant_frequency (P, D) [Hz], dominant_amplitude,
///                     spectrum/{frequency [Hz], amplitude (P, K) [N/m], final_value [N/m]},
///                     speed/{envelope, correlation, front}/{speed, speed_error [m/s], delay [s]},
///                     events/{offline_time, stored_time [s], offline_value, stored_value [N/m],
///                     match} (P, 4), events/kinds (a run with probes only)
///   /statics/...      x, y [l]; sigma_xx, sigma_yy, sigma_xy (R, N) [1] (and *_error of an
///                     ensemble); map/{y, sigma_yy}; width, fwhm [l], peaks; width_slope_below,
///                     width_slope_above (and *_error); symmetry/{distance, xx, yy, xy}
///   /elastic/<ref>/   y [l]; sigma_xx, sigma_yy, sigma_xy (Y, N) [1]; fwhm, width [l];
///                     width_slope_below, fwhm_slope_below, rms_yy; attrs height_l, force_height_l,
///                     nu, load_width_l
///   /estimates/...    width_slope_below, width_slope_above, misfit/<ref>/{xx, yy, xy},
///                     symmetry/{xx, yy, xy}, wall_shear: each {value, error, plain, bias};
///                     width_convergence/{realizations, value, error}; rows/{y, width, width_error,
///                     peak, peak_error}
///   /fits/{below,above}/  per row y [l], reduced_chi2_*, parabolic_D [l], parabolic_amplitude,
///                     hyperbolic_c, hyperbolic_w [l], elastic_amplitude, best; attrs best_joint,
///                     joint_reduced_chi2_*
///   /dispersion/      (a run with /wavefield) {longitudinal, transverse}/{mode, k [rad/m], omega,
///                     omega_error, width, width_error [rad/s], q, phase_velocity, group_velocity
///                     [m/s], attenuation_length [m], resolved} with attrs long_wavelength_speed(_error)
///                     [m/s], cutoff(_error), ioffe_regel [rad/s], last_resolved_mode; k, omega,
///                     power_l, power_t (k, omega) [m²/s²]; attrs resolution [rad/s], record [s],
///                     bands, realizations, moduli_c_l, moduli_c_t [m/s], source, bin_m, lx_m
///   /coherence/       time [s], y [m], fraction, error (y, time) [1]; attrs kind, realizations
///   /depth_decay/     depth [m], amplitude [m/s]; attrs length, length_error [m], geometry
/// A row-source or pulsed run has no Green function: its analysis.h5 holds /geometry and the
/// three wave groups only (`has_statics` false).
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace granwave::io {

/// One estimate of a property of the ensemble-mean response (docs/estimators.md).
struct Estimate {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double value = nan;  ///< jackknife bias-corrected (k ≥ 2), else the plain value
  double error = nan;  ///< standard error: the jackknife's (k ≥ 2), else the fit's
  double plain = nan;  ///< the statistic of the mean of all k realisations
  double bias = nan;   ///< the jackknife's bias estimate of `plain` (plain − value); NaN for k = 1
  long realizations = 0;
};

/// The estimate from the first k of the realisations, for k = ⌈K/4⌉, ⌈K/2⌉ and K.
struct ConvergencePoint {
  long realizations = 0;
  Estimate estimate;
};

/// What the analysis reports of the static response, with their errors (/estimates).
struct StaticEstimates {
  std::string method;                    ///< "jackknife over realisations" or "fit (one run)"
  long realizations = 0;
  Estimate width_slope_below, width_slope_above;  ///< W/|y| [1]
  std::vector<ConvergencePoint> width_convergence;  ///< W/|y| below at K/4, K/2, K
  bool settled = true;                   ///< every point of width_convergence agrees with the last within 2 errors
  std::vector<double> row_y;             ///< [l] the analysed rows (ascending)
  std::vector<Estimate> row_width;       ///< [l] W(y) of each row
  std::vector<Estimate> row_peak;        ///< [1] fitted peak of ±σ_yy·l/f of each row
  std::vector<std::string> references;   ///< names of the elastic references (statics.references)
  std::vector<Estimate> misfit_xx, misfit_yy, misfit_xy;  ///< [1] noise-free relative RMS, per reference
  Estimate symmetry_xx, symmetry_yy, symmetry_xy;  ///< [1] up–down symmetry pooled over the mirrored rows, noise removed
  Estimate wall_shear;                   ///< [1] fitted peak |σ_xy|·l/f on the row nearest the bottom wall
  double wall_row_y = Estimate::nan;     ///< [l] that row
};

/// A wave speed from arrival times against distance (/waves/speed/<method>).
struct WaveSpeed {
  double speed = 0.0;        ///< [m/s]
  double speed_error = 0.0;  ///< [m/s]
  double delay = 0.0;        ///< [s] intercept
};

/// /waves: per probe p of P, row-major where a dataset has columns.
struct WavesContent {
  std::vector<double> probe_position;  ///< [l] P × 2
  std::vector<double> distance;        ///< [m]
  std::vector<double> arrival_envelope;  ///< [s]
  double envelope_fraction = 0.0;      ///< [1] of the envelope's maximum
  std::vector<double> arrival_correlation;  ///< [s]
  long reference_probe = 0;
  std::vector<double> correlation_coefficient;  ///< [1]
  std::vector<double> arrival_front;   ///< [s]
  std::size_t dominant_count = 0;      ///< D
  std::vector<double> dominant_frequency;  ///< [Hz] P × D (NaN: fewer peaks)
  std::vector<double> dominant_amplitude;  ///< [N/m] P × D
  std::vector<double> frequency;       ///< [Hz] K
  std::vector<double> amplitude;       ///< [N/m] P × K
  std::string window;                  ///< "hann" or "other"
  std::vector<double> final_value;     ///< [N/m]
  std::string baseline;                ///< where final_value came from
  WaveSpeed envelope, correlation, front;
  std::vector<double> offline_time, stored_time;    ///< [s] P × 4 (A, B, A', B'; NaN: none)
  std::vector<double> offline_value, stored_value;  ///< [N/m] P × 4
  std::vector<std::uint8_t> match;                  ///< P × 4
  std::vector<std::string> event_kinds;             ///< column order of the event tables
  double event_tolerance = 0.0;                     ///< [s]
};

/// /statics: R analysed rows × N columns, stresses per unit force [1].
struct StaticsContent {
  std::vector<double> x, y;                          ///< [l] N columns, R rows
  std::vector<double> sigma_xx, sigma_yy, sigma_xy;  ///< [1] R × N
  std::vector<double> sigma_xx_error, sigma_yy_error, sigma_xy_error;  ///< [1] R × N, or empty (one run)
  std::vector<double> map_y;                         ///< [l] every row of the field
  std::vector<double> map_sigma_yy;                  ///< [1] map_y × N
  double wall_margin = 0.0;                          ///< [l]
  std::vector<double> width, fwhm;                   ///< [l] per row
  std::vector<double> peaks;                         ///< [1] per row
  double width_slope_below = 0.0, width_slope_below_error = 0.0;  ///< [1]
  double width_slope_above = 0.0, width_slope_above_error = 0.0;  ///< [1]
  std::vector<double> symmetry_distance;             ///< [l]
  std::vector<double> symmetry_xx, symmetry_yy, symmetry_xy;  ///< [1]
};

/// /elastic/<name>: an elastic reference on Y rows × the N columns of /statics/x.
struct ElasticReferenceContent {
  std::string name;
  std::vector<double> y;                             ///< [l]
  std::vector<double> sigma_xx, sigma_yy, sigma_xy;  ///< [1] Y × N
  std::vector<double> fwhm, width;                   ///< [l] per row
  double width_slope_below = 0.0, fwhm_slope_below = 0.0, rms_yy = 0.0;  ///< [1]
  double height = 0.0, force_height = 0.0, load_width = 0.0;  ///< [l]
  double nu = 0.0;                                   ///< [1]
};

/// /fits/below or /fits/above: the theory fits per row and jointly.
struct FitsContent {
  std::vector<double> y;  ///< [l]
  std::vector<double> reduced_chi2_elastic, reduced_chi2_parabolic, reduced_chi2_hyperbolic;  ///< [1]
  std::vector<double> parabolic_D;          ///< [l]
  std::vector<double> parabolic_amplitude;  ///< [1]
  std::vector<double> hyperbolic_c;         ///< [1]
  std::vector<double> hyperbolic_w;         ///< [l]
  std::vector<double> elastic_amplitude;    ///< [1]
  std::vector<std::string> best;            ///< per row
  std::string best_joint;
  double joint_reduced_chi2_elastic = 0.0, joint_reduced_chi2_parabolic = 0.0, joint_reduced_chi2_hyperbolic = 0.0;
};

/// One branch of /dispersion, per mode m = 1 … M.
struct BranchContent {
  std::string name;  ///< longitudinal | transverse
  std::vector<double> mode;                         ///< [1]
  std::vector<double> k;                            ///< [rad/m]
  std::vector<double> omega, omega_error;           ///< [rad/s]
  std::vector<double> width, width_error;           ///< Γ [rad/s]
  std::vector<double> q;                            ///< [1]
  std::vector<double> phase_velocity, group_velocity;  ///< [m/s]
  std::vector<double> attenuation_length;           ///< [m]
  std::vector<std::uint8_t> resolved;               ///< 0/1
  double long_wavelength_speed = 0.0, long_wavelength_speed_error = 0.0;  ///< [m/s]
  double cutoff = 0.0, cutoff_error = 0.0;          ///< [rad/s]
  double ioffe_regel = 0.0;                         ///< [rad/s] NaN: none
  long last_resolved_mode = 0;
};

/// /dispersion, /coherence and /depth_decay.
struct DispersionContent {
  BranchContent longitudinal, transverse;
  std::vector<double> k, omega;         ///< [rad/m], [rad/s] axes of the power maps
  std::vector<double> power_l, power_t;  ///< [m²/s²] k × omega
  double resolution = 0.0;              ///< [rad/s]
  double record = 0.0;                  ///< [s]
  long bands = 0, realizations = 0;
  double moduli_c_l = 0.0, moduli_c_t = 0.0;  ///< [m/s] from the stiffness matrix
  std::string source;                   ///< point | row
  double bin = 0.0, lx = 0.0;           ///< [m]
  std::vector<double> coherence_time, coherence_y;  ///< [s], [m]
  std::vector<double> coherence_fraction, coherence_error;  ///< [1] y × time
  std::string coherence_kind;
  long coherence_realizations = 0;
  std::vector<double> decay_depth, decay_amplitude;  ///< [m], [m/s]
  double decay_length = 0.0, decay_length_error = 0.0;  ///< [m]
  std::string decay_geometry;
};

/// Everything analysis.h5 holds.
struct AnalysisContent {
  std::string kind;                      ///< run | ensemble
  std::string source, scene_name, scene_text;
  long seed = 0;
  std::vector<std::pair<std::string, std::string>> attributes;  ///< extra text root attributes
  double cell = 0.0;                     ///< [m]
  double lx = 0.0, force_height = 0.0, strip_height = 0.0;  ///< [l]
  double nu = 0.0;                       ///< [1]
  std::string walls;                     ///< rough | smooth
  double force = 0.0;                    ///< [N]
  std::optional<WavesContent> waves;
  StaticsContent statics;
  std::vector<ElasticReferenceContent> elastic;
  StaticEstimates estimates;
  std::optional<FitsContent> fits_below, fits_above;
  bool has_statics = true;  ///< false: a wave-only analysis (no /statics, /elastic, /estimates, /fits)
  std::optional<DispersionContent> dispersion;
};

/// Writes `path` (under a temporary name, renamed when complete).
void write_analysis_h5(const std::string& path, const AnalysisContent& c);

/// What the readers of analysis.h5 take back: /statics's rows (x, y, sigma_*, the width slopes
/// with their errors) and, with /waves, its three wave speeds; the rest of the content is left
/// empty. InputError naming the file if it is not an analysis.h5 or a wave-only one.
AnalysisContent read_analysis_h5(const std::string& path);

}  // namespace granwave::io
