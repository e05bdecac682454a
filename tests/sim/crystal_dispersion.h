#pragma once
/// The linearised dispersion of a triangular lattice of equal discs in contact, in closed form:
/// the reference that tests/sim/test_crystal_dispersion.cpp measures a simulated crystal against.
///
/// Each site carries (u_x, u_y, θ). A bond a → b = a·n (n unit, t = (−n_y, n_x)) has, to first
/// order in δ = u_b − u_a and the rotations, the energy
///   ½ [k_n (n·δ)² − (f/a)(t·δ)² + k_t s²],   s = t·δ − ℓ(θ_a + θ_b),  ℓ = a/2,
/// k_n = −df_n/dr, f the compressive normal force (the −f/a term: the turning of a compressed
/// bond), k_t the tangential spring on the slip s of the contact point at mid-overlap. With the
/// Bloch wave (U, Θ) e^{i k·R} and φ = a k·n, each of the three bond directions adds
///   D_UU += 2(1 − cos φ) [k_n n nᵀ + (k_t − f/a) t tᵀ]
///   D_UΘ += 2i ℓ k_t sin φ t,   D_ΘU = D_UΘ*
///   D_ΘΘ += 2(1 + cos φ) ℓ² k_t
/// to the 3×3 Hermitian D(k) with ω² the eigenvalues of M^{-1/2} D M^{-1/2}, M = diag(m, m, I).
#include <Eigen/Dense>

namespace granwave::test {

/// The lattice and its contacts. Bonds along bond_angle + j·60°.
struct TriangularLattice {
  double a = 0.0;           ///< spacing = centre distance [m]
  double kn = 0.0;          ///< normal stiffness −df_n/dr [N/m]
  double kt = 0.0;          ///< tangential stiffness [N/m]
  double f = 0.0;           ///< normal force, compressive [N]
  double mass = 0.0;        ///< [kg]
  double inertia = 0.0;     ///< [kg·m²]
  double bond_angle = 0.0;  ///< direction of one bond [rad]: 0 bonds along x, π/2 along y
  bool prestress = true;    ///< the −f/a term (off: to show that a test notices it)
  bool rotation = true;     ///< the rotations and their coupling D_UΘ (off: likewise; no rotational branch)
};

/// D(k) [N/m; N; N·m] for the wavevector (kx, ky) [rad/m], unknowns (U_x, U_y, Θ).
Eigen::Matrix3cd dynamical_matrix(const TriangularLattice& lattice, double kx, double ky);

/// The three branches at (kx, ky) [rad/s]: the longitudinal (the eigenvector most along k), the
/// transverse acoustic and the rotational (the larger Θ weight of the other two; 0 without rotations).
struct CrystalBranches {
  double longitudinal = 0.0, transverse = 0.0, rotational = 0.0;  ///< ω [rad/s]
};
CrystalBranches crystal_branches(const TriangularLattice& lattice, double kx, double ky);

/// The frequency velocity Verlet with step dt [s] gives a harmonic mode of frequency ω [rad/s]:
/// the map's eigenvalues e^{±iω' dt} with sin(ω' dt/2) = ω dt/2 (exact for the linear map).
double verlet_frequency(double omega, double dt);

}  // namespace granwave::test
