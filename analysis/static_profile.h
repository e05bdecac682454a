#pragma once
/// Static response profiles σ_yy(x) at fixed height and their shape: width (FWHM and its slope
/// with depth), peaks and up–down symmetry (DESIGN §4; paper §"Width of the Stress Profile").
/// The fits of the three theories to them are analysis/profile_fit.h.
///
/// Conventions. x and y are in units of the cell size l, with the force at the origin and y
/// upward; the models depend on the distance |y| from the force, so a row below it (y < 0,
/// compression) and one above it (y > 0, dilatation) are fitted alike. Values are σ_yy per unit
/// force, σ_yy·l/f [1], so that ∫σ_yy dx is the fraction of the force crossing the row (1 for
/// the paper's layer between the force and one wall; less when the force splits between the two
/// halves of a strip, negative above the force).
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace granwave::analysis {

/// A σ_yy(x) profile at one height.
struct Profile {
  double y = 0.0;              ///< [l] height of the row relative to the force (depth = −y)
  std::vector<double> x;       ///< [l] strictly increasing
  std::vector<double> value;   ///< [1] σ_yy per unit force
  std::vector<double> error;   ///< [1] standard error of each value (e.g. ensemble); empty = none
};

/// Throws InputError (prefixed by `what`) unless x is strictly increasing and x, v have the same
/// size ≥ 2: the samples every profile function here, and every fit, takes.
void check_samples(const std::vector<double>& x, const std::vector<double>& v, const char* what);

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
/// for σ_xy (the single definition; docs/formats.md and report.md quote it). 0 means the dilatation above the force mirrors the compression
/// below it exactly — the paper's "σ_ii(x,y) ≈ σ_ii(x,−y)", which compares magnitudes: in a linear
/// medium the response to a downward force is exactly odd in y for σ_xx, σ_yy. `below` and `above`
/// are sampled on the same x at mirrored heights. NaN if `below` is identically zero.
double symmetry(const std::vector<double>& below, const std::vector<double>& above,
                Parity parity = Parity::odd);

}  // namespace granwave::analysis
