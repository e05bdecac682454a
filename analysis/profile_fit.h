#pragma once
/// The three theories of the static response fitted to σ_yy(x) profiles (DESIGN §4; paper: the
/// hyperbolic / parabolic / elastic comparison). Profiles and their conventions:
/// analysis/static_profile.h.
///
/// Models (f = 1, A the fitted or fixed amplitude = ∫σ_yy dx):
/// - parabolic (diffusive, q-model continuum): σ = A/(√(2π) s) exp(−x²/(2s²)), s² = 2 D |y|, so the
///   width grows as √|y|. Parameters D [l] and A.
/// - hyperbolic (two characteristics at x = ±c|y|): σ = (A/2)[g_w(x − c|y|) + g_w(x + c|y|)], g_w a
///   normalised Gaussian of standard deviation w [l]. Parameters c [–] (reported ≥ 0), w, A. Per
///   depth w is free; in the joint fit c and w are shared by all depths (pure propagation).
/// - elastic: A·r(x) for a reference profile r computed elsewhere (analysis/elastic.h, or
///   Flamant's (2/π)(1/y)(1+(x/y)²)⁻²) on the same x; A fitted, or fixed (nothing fitted).
/// The amplitude is fitted by default; FitOptions::fit_amplitude = false fixes it (force balance).
///
/// Fits are Levenberg–Marquardt with analytic Jacobians (Eigen). Standard errors come from the
/// covariance (JᵀWJ)⁻¹: when per-point errors are given they are taken as absolute (W = 1/err²);
/// without them W = 1 and the covariance is scaled by the residual variance χ²/dof.
#include <limits>
#include <string>
#include <vector>

#include "analysis/static_profile.h"

namespace granwave::analysis {

/// The three theories.
/// `width` is not a theory: the smooth peak the widths are measured on (fit_width).
enum class Model { parabolic, hyperbolic, elastic, width };
/// "parabolic", "hyperbolic", "elastic", "width".
const char* to_string(Model model);

/// Result of one least-squares fit.
struct FitResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Model model = Model::elastic;
  std::vector<std::string> names;   ///< fitted parameters (fixed ones are not listed)
  std::vector<double> params;       ///< values, same order
  std::vector<double> std_errors;   ///< standard errors; +inf if not determined by the data
  std::vector<double> covariance;   ///< of the fitted parameters, row-major n_params²; scaled as std_errors
  double amplitude = nan;           ///< [f] the amplitude used, fitted or fixed
  double rms = nan;                 ///< [1] RMS of model − data (unweighted)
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

/// The width of a row (issue 18): a smooth single peak fitted to the profile, so that its full
/// width at half maximum is a smooth function of the data. The FWHM of the sampled profile is not:
/// its maximum is the largest of several noisy samples and its half-maximum crossings move to the
/// first noisy sample below half, so noise narrows it (the bias that made W/|y| of an ensemble mean
/// grow with the number of realisations averaged).
///
/// The peak is Pearson VII, v(x) = A c_m / b · (1 + (x/b)²)^−m with c_m = Γ(m)/(√π Γ(m − ½)) (so that
/// ∫v dx = A), centred on the force (x = 0), summed over the periodic images x + nL, |n| ≤ 4, when a
/// period L is given (the rows of a run are periodic in x). m = 2, b = |y| is Flamant's half-plane
/// profile; m → ∞ a Gaussian; m = 1 a Lorentzian; m is fitted within [1, 40]. The fit is unweighted
/// (profile.error is not used), so the quantity it estimates is the same for any number of
/// realisations averaged: the least-squares peak of this family closest to the mean profile.
struct WidthFit {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  FitResult fit;             ///< parameters "amplitude" A [f], "b" [l], "m" [1]
  double width = nan;        ///< [l] FWHM of the fitted curve, its images included; NaN if it does
                             ///< not fall to half within ±L/2
  double width_error = nan;  ///< [l] from the fit covariance (scaled by the residual variance)
  double peak = nan;         ///< [1] the fitted curve at x = 0
  double peak_error = nan;   ///< [1] likewise
};

/// The value of the width model at x (parameters as in WidthFit; period 0: no images).
double width_model(double x, double amplitude, double b, double m, double period);

/// Fits the width model to a positive-peaked profile (pass −σ_yy above the force). `period` [l]:
/// L of the periodic row, or 0 for none. The fit is unweighted; profile.error, when given, is the
/// standard error of each point and makes the parameters' covariance the sandwich estimate of
/// those errors instead of the residual-scaled one. `start`: {A, b, m} to start from (e.g. the
/// fit of a similar profile), else three starts from the sampled FWHM. Throws InputError on
/// malformed profiles, NumericalError if no start converges to a finite cost.
WidthFit fit_width(const Profile& profile, double period, const std::vector<double>& start = {});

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

}  // namespace granwave::analysis
