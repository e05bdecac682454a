#pragma once
/// Elasticity references for the static Green function (DESIGN §4 "Elasticity references").
///
/// Linear isotropic elasticity in plane strain, Poisson ratio ν; the Young modulus drops out of
/// the stresses. Convention everywhere in this header: compression positive, y upward, the
/// force f = 1 applied downward at x = 0, y = 0, depth d = −y (positive below the force).
/// Stresses are per unit force [1/length]; lengths are in any consistent unit (the CLI uses
/// the coarse-graining cell l). Displacements are given as μ·u per unit force [dimensionless],
/// μ the shear modulus, in the y-up frame (u_y < 0 below a downward force).
///
/// The periodic problems (layer, strip) are solved mode by mode in a Fourier series in x,
/// k_n = 2πn/L_x, with the exact solution of each mode in y: an Airy stress function
/// φ = cos(kx) f(y), f a combination of e^{±ky}, y e^{±ky}, written as decaying exponentials
/// from each face of each sub-layer so that no term exceeds O(1) for any k·H (no overflow and
/// no cancellation for k·H up to 10⁴ and beyond). The k = 0 mode is exact: uniform σ_yy from
/// the force balance, σ_xx = ν/(1−ν) σ_yy since a periodic box of fixed width has ε_xx = 0.
#include <vector>

namespace granwave::analysis::elastic {

/// A periodic elastic problem: which geometry, which walls, and the load.
struct ElasticProblem {
  enum class Kind {
    Layer,  ///< the layer between the load plane y = 0 and one wall at depth H (paper's problem)
    Strip   ///< the whole strip between two walls, the force inside it at force_height
  };
  enum class Walls {
    Rough,  ///< clamped: u_x = u_y = 0
    Smooth  ///< frictionless and rigid: σ_xy = 0, u_y = 0
  };
  Kind kind = Kind::Layer;
  Walls walls = Walls::Rough;
  double height = 20.0;        ///< H [length]: layer: load plane to wall; strip: wall to wall
  double width = 40.0;         ///< L_x [length]: period in x
  double nu = 0.28;            ///< Poisson ratio ν [1], −1 < ν < 1/2 (paper: ν_e ≈ 0.28)
  double load_width = 0.5;     ///< s [length]: standard deviation of the Gaussian load Q(x); 0: point force
  double force_height = -1.0;  ///< strip: height of the force above the bottom wall [length]; < 0 → H/2
  int modes = 0;               ///< M: modes n = 1..M kept; 0 → automatic (dropped terms < 1e-16 relative)

  /// Throws InputError naming the field if a value is out of range.
  void validate() const;
  /// The force height actually used [length] (H/2 if unset; H for the layer).
  double resolved_force_height() const;
  /// The number of modes actually used for these depths (automatic if modes == 0).
  int resolved_modes(const std::vector<double>& depths) const;
  /// Depth range [d_min, d_max] of the elastic body [length]: layer [0, H], strip [−(H−h₀), h₀].
  double min_depth() const;
  double max_depth() const;
};

/// Fields on a (depth × x) grid, row-major: value(i, j) at depths[i], x[j].
struct StressProfile {
  std::vector<double> x;         ///< [length]
  std::vector<double> depth;     ///< [length], d = −y
  std::vector<double> sigma_xx;  ///< [force/length] per unit force, compression positive
  std::vector<double> sigma_yy;  ///< [force/length] per unit force, compression positive
  std::vector<double> sigma_xy;  ///< [force/length] per unit force, compression positive
  std::vector<double> mu_ux;     ///< μ u_x per unit force [1]
  std::vector<double> mu_uy;     ///< μ u_y per unit force [1], y upward
  int modes = 0;                 ///< modes summed

  std::size_t index(std::size_t i, std::size_t j) const { return i * x.size() + j; }
  /// One row (fixed depth) of a field.
  std::vector<double> row(const std::vector<double>& field, std::size_t i) const;
};

/// Solves the problem and sums the series at the given points. Depths must lie in
/// [min_depth(), max_depth()]; in the strip d = 0 is taken just below the force (d < 0 above).
/// If x is a uniform grid whose step divides L_x the modes are summed with an FFTW
/// complex-to-real transform (modes beyond the grid's Nyquist are folded exactly); otherwise
/// by direct summation. Both give the same values to round-off.
StressProfile solve(const ElasticProblem& problem, const std::vector<double>& x,
                    const std::vector<double>& depths);

/// The uniform periodic grid x_j = −L_x/2 + j·step, j = 0 … ⌊L_x/step⌋ (both ends if step divides L_x).
std::vector<double> grid(double width, double step);

/// Full width at half maximum of a single-peaked profile: linear interpolation of the two
/// half-maximum crossings on either side of the largest value; NaN if a side never crosses.
double fwhm(const std::vector<double>& x, const std::vector<double>& profile);

/// One point's stress (compression positive) [force/length] per unit force.
struct Stress {
  double xx = 0, yy = 0, xy = 0;
};

/// Flamant (Boussinesq line load) on an elastic half-plane, force f downward at the surface
/// point (0, 0), at (x, depth d > 0), compression positive:
///   σ_yy = (2f/π) d³/(x²+d²)², σ_xx = (2f/π) x² d/(x²+d²)², σ_xy = −(2f/π) x d²/(x²+d²)²,
/// i.e. σ_yy = (2/π)(f/d)(1 + (x/d)²)^{−2}, FWHM = 2√(√2−1) d ≈ 1.287 d; independent of ν.
/// Reference: K. L. Johnson, Contact Mechanics (CUP 1985), §2.2, eq. (2.15) (there tension
/// positive with z into the solid; σ_xy changes sign with y = −z).
Stress flamant(double x, double depth, double f = 1.0);

/// Kelvin point force in an infinite plane (plane strain), force f downward at the origin,
/// at (x, depth d) (d < 0 above the force), compression positive. With r = |(x, −d)|,
/// n = (x, −d)/r and P = (0, −f), tension-positive
///   σ_ij = −[(1−2ν)(P_i n_j + P_j n_i − (P·n) δ_ij) + 2 (P·n) n_i n_j] / (4π(1−ν) r),
/// so below the force σ_yy = f d [(1−2ν) + 2d²/r²] / (4π(1−ν) r²) and above it the same with
/// the opposite sign (tension). Each half-plane carries f/2.
/// Reference: the two-dimensional Kelvin solution, e.g. J. R. Barber, Elasticity (Springer), and
/// the full-plane limit of E. Melan, Z. Angew. Math. Mech. 12, 343 (1932). The tests check that
/// it is in equilibrium (tractions on a circle balance P) and that the strip tends to it.
Stress kelvin(double x, double depth, double nu, double f = 1.0);

}  // namespace granwave::analysis::elastic
