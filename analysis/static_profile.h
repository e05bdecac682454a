#pragma once
/// Analysis of static response profiles σ_yy(x) at fixed height (DESIGN §4; paper §"Width of the
/// Stress Profile" and the hyperbolic / parabolic / elastic comparison).
///
/// Conventions. x and y are in units of the cell size l, with the force at the origin and y
/// upward; the models depend on the distance |y| from the force, so a row below it (y < 0,
/// compression) and one above it (y > 0, dilatation) are fitted alike. Values are σ_yy per unit
/// force in units of f/l, so that ∫σ_yy dx is the fraction of the force crossing the row (1 for
/// the paper's layer between the force and one wall; less when the force splits between the two
/// halves of a strip, negative above the force).
///
/// Models (f = 1, A the fitted or fixed amplitude = ∫σ_yy dx):
/// - parabolic (diffusive, q-model continuum): σ = A/(√(2π) s) exp(−x²/(2s²)), s² = 2 D |y|, so the
///   width grows as √|y|. Parameters D [l] and A.
/// - hyperbolic (two characteristics at x = ±c|y|): σ = (A/2)[g_w(x − c|y|) + g_w(x + c|y|)], g_w a
///   normalised Gaussian of standard deviation w [l]. Parameters c [–] (reported ≥ 0), w, A. Per
///   depth w is free; in the joint fit c and w are shared by all depths (pure propagation).
/// - elastic: A·r(x) for a reference profile r computed elsewhere (probes' elasticity solver, or
///   Flamant's (2/π)(1/y)(1+(x/y)²)⁻²) on the same x; A fitted, or fixed (nothing fitted).
/// The amplitude is fitted by default; FitOptions::fit_amplitude = false fixes it (force balance).
///
/// Fits are Levenberg–Marquardt with analytic Jacobians (Eigen). Standard errors come from the
/// covariance (JᵀWJ)⁻¹: when per-point errors are given they are taken as absolute (W = 1/err²);
/// without them W = 1 and the covariance is scaled by the residual variance χ²/dof.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace granwave::analysis {

/// A σ_yy(x) profile at one height.
struct Profile {
  double y = 0.0;              ///< [l] height of the row relative to the force (depth = −y)
  std::vector<double> x;       ///< [l] strictly increasing
  std::vector<double> value;   ///< [f/l] σ_yy per unit force
  std::vector<double> error;   ///< [f/l] standard error of each value (e.g. ensemble); empty = none
};

/// Full width at half maximum of the main (global-maximum) peak.
struct Fwhm {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double width = nan;       ///< [x units] right − left; NaN unless bounded
  double left = nan;        ///< [x units] half-maximum crossing left of the peak (NaN if none)
  double right = nan;       ///< [x units] crossing right of the peak (NaN if none)
  double peak_x = nan;      ///< [x units] sample of the maximum
  double peak_value = nan;  ///< the maximum (sampled, not interpolated)
  bool bounded = false;     ///< false: no positive maximum, or the profile never falls below half on
                            ///< some side within the window (width is then NaN)
};

/// FWHM: from the sampled maximum walk outwards to the first sample below half of it on each side
/// and interpolate the crossing linearly between that sample and its inner neighbour. For a
/// negative (dilatation) profile pass −v. Throws InputError unless x is strictly increasing and
/// x, v have the same size ≥ 2.
Fwhm fwhm(const std::vector<double>& x, const std::vector<double>& v);

/// A local maximum of a profile.
struct Peak {
  std::size_t index = 0;  ///< sample index (middle of a flat top)
  double x = 0;           ///< [x units]
  double value = 0;
  double prominence = 0;  ///< height above the higher of the two bases (topographic prominence)
};

/// Interior local maxima whose prominence is ≥ prominence_fraction × the global maximum, by
/// position. The prominence of a peak is its height above the higher of its two bases, each base
/// being the lowest sample between the peak and the nearest higher sample on that side (or the
/// window's end). Samples at the window's ends are never peaks (their prominence is undefined).
/// Empty if the global maximum is ≤ 0.
std::vector<Peak> find_peaks(const std::vector<double>& x, const std::vector<double>& v,
                             double prominence_fraction);

/// Number of significant peaks (find_peaks().size()): 1 for elastic / parabolic, 2 for hyperbolic.
int count_peaks(const std::vector<double>& x, const std::vector<double>& v,
                double prominence_fraction);

/// The three theories.
enum class Model { parabolic, hyperbolic, elastic };
/// "parabolic", "hyperbolic", "elastic".
const char* to_string(Model model);

/// Result of one least-squares fit.
struct FitResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Model model = Model::elastic;
  std::vector<std::string> names;   ///< fitted parameters (fixed ones are not listed)
  std::vector<double> params;       ///< values, same order
  std::vector<double> std_errors;   ///< standard errors; +inf if not determined by the data
  double amplitude = nan;           ///< [f] the amplitude used, fitted or fixed
  double rms = nan;                 ///< [f/l] RMS of model − data (unweighted)
  double chi2 = nan;                ///< Σ((model − data)/error)², error = 1 when none given
  double reduced_chi2 = nan;        ///< chi2/dof (without errors: the residual variance)
  int n_points = 0;
  int n_params = 0;
  int dof = 0;                      ///< n_points − n_params
  int iterations = 0;
  bool converged = false;

  /// Value of a fitted parameter by name; throws InputError if it was not fitted.
  double param(const std::string& name) const;
  /// Standard error of a fitted parameter by name.
  double error(const std::string& name) const;
};

/// Options shared by the fits.
struct FitOptions {
  bool fit_amplitude = true;  ///< false: amplitude fixed to `amplitude` (force balance)
  double amplitude = 1.0;     ///< [f] the fixed amplitude; for the elastic model, the factor on r
  int max_iterations = 200;   ///< Levenberg–Marquardt iterations per start
};

/// Parabolic model values at x for height y: parameters D [l], amplitude [f].
std::vector<double> parabolic_profile(const std::vector<double>& x, double y, double diffusion,
                                      double amplitude);
/// Hyperbolic model values at x for height y: c, w [l], amplitude [f].
std::vector<double> hyperbolic_profile(const std::vector<double>& x, double y, double c, double w,
                                       double amplitude);
/// Flamant (Boussinesq) half-plane profile (2/π)(A/|y|)(1 + (x/y)²)⁻², the paper's Eq. (3).
std::vector<double> flamant_profile(const std::vector<double>& x, double y, double amplitude);

/// Fits at one height. Parameters: parabolic {"D", "amplitude"}; hyperbolic {"c", "w",
/// "amplitude"}; elastic {"amplitude"} or none. Throws InputError on malformed profiles or y = 0.
FitResult fit_parabolic(const Profile& profile, const FitOptions& options = {});
FitResult fit_hyperbolic(const Profile& profile, const FitOptions& options = {});
FitResult fit_elastic(const Profile& profile, const std::vector<double>& reference,
                      const FitOptions& options = {});

/// Joint fits over heights with shared parameters (D; c and w; the amplitude).
FitResult fit_parabolic_joint(const std::vector<Profile>& profiles,
                              const FitOptions& options = {});
FitResult fit_hyperbolic_joint(const std::vector<Profile>& profiles,
                               const FitOptions& options = {});
FitResult fit_elastic_joint(const std::vector<Profile>& profiles,
                            const std::vector<std::vector<double>>& references,
                            const FitOptions& options = {});

/// Which theory describes the data best, at each height and jointly. "Best" is the lowest
/// reduced χ² (the residual per degree of freedom, so a model with more parameters must earn
/// them); a fit with no degree of freedom or a non-finite χ² never wins.
struct TheoryComparison {
  struct AtHeight {
    double y = 0;
    FitResult parabolic, hyperbolic, elastic;  ///< elastic only if has_elastic
    Model best = Model::parabolic;
  };
  std::vector<AtHeight> heights;
  FitResult parabolic, hyperbolic, elastic;  ///< joint fits
  Model best = Model::parabolic;             ///< joint
  bool has_elastic = false;
};

/// Fits all three models per height and jointly. elastic_references: one reference profile per
/// profile (same x), or empty to compare parabolic and hyperbolic only.
TheoryComparison compare_theories(const std::vector<Profile>& profiles,
                                  const std::vector<std::vector<double>>& elastic_references = {},
                                  const FitOptions& options = {});

/// Least-squares slope of W(y): through the origin (W = k y) and with intercept (W = a + k y).
/// Standard errors from the residual variance (NaN when there is no degree of freedom).
struct WidthSlope {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double slope_origin = nan, slope_origin_error = nan;
  double slope = nan, slope_error = nan;
  double intercept = nan, intercept_error = nan;
  int n = 0;
};
/// depths and widths in the same units (e.g. l); points with a non-finite width are skipped.
/// Throws InputError on size mismatch.
WidthSlope width_slope(const std::vector<double>& depths, const std::vector<double>& widths);

/// How a component transforms under the mirror y → −y for a vertical force: σ_xx and σ_yy are odd
/// (compression below, the same dilatation above), σ_xy is even.
enum class Parity { odd, even };

/// Up–down symmetry of the response: ‖σ(x, −|y|) − p·σ(x, +|y|)‖₂ / ‖σ(x, −|y|)‖₂ with p = −1 for
/// odd, +1 for even components, i.e. ‖σ(x,−|y|) + σ(x,|y|)‖ for σ_xx, σ_yy and ‖σ(x,−|y|) − σ(x,|y|)‖
/// for σ_xy (the single definition; README and report.md quote it). 0 means the dilatation above the force mirrors the compression
/// below it exactly — the paper's "σ_ii(x,y) ≈ σ_ii(x,−y)", which compares magnitudes: in a linear
/// medium the response to a downward force is exactly odd in y for σ_xx, σ_yy. `below` and `above`
/// are sampled on the same x at mirrored heights. NaN if `below` is identically zero.
double symmetry(const std::vector<double>& below, const std::vector<double>& above,
                Parity parity = Parity::odd);

}  // namespace granwave::analysis
