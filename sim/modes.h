#pragma once
/// The linear vibrations and the elastic moduli of a packing from its stiffness matrix K
/// (sim/stiffness.h) about the reference state: the network of the static solve (walls fixed,
/// rattlers and grains without contacts out), sticking tangential springs and rotations when
/// friction is on. The dynamical matrix is D = M^{-1/2} K M^{-1/2}, M the masses [kg] and moments
/// of inertia [kg·m²] of the unknowns; its eigenvalues are ω² [rad²/s²].
#include <cstdint>
#include <vector>

#include <Eigen/Sparse>

#include "sim/contact_network.h"
#include "sim/stiffness.h"

namespace granwave {

/// The unknowns and the stiffness of a packing's network: what the modes and the moduli share.
struct NetworkStiffness {
  DofMap map;
  Eigen::SparseMatrix<double> K;  ///< [N/m] translation rows, [N·m] / [N] rotation ones
  Eigen::VectorXd mass;           ///< per unknown: mass [kg] or moment of inertia [kg·m²]
};

/// K and M of the network `net` of `g` under `law` (tangential springs and rotations when
/// `friction`), the grains of `rattlers` left out as the static solve leaves them.
NetworkStiffness network_stiffness(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, bool friction,
                                   const std::vector<std::uint8_t>& rattlers);

/// The 2D elastic constants of the packing between its walls, in Voigt form (ε_xx, ε_yy, γ_xy =
/// 2 ε_xy) [N/m]: the energy of a uniform strain (affine on every grain, walls included) after the
/// mobile grains relax (K u = −∂E/∂u), per area A enclosed by the walls: E / A = ½ εᵀ C ε. These
/// are the moduli the long-wavelength waves of the linear dynamics see (the Hessian's prestress
/// term −f/r included). The walls' mutual contacts are not in the network, so a packing of height
/// H between the walls has about one layer of contacts less than its area holds: C and ρ are
/// biased low by O(d/H), d a grain diameter (a 14-row crystal: −6 % in c11, −8 % in ρ; c_l, c_t
/// by the ratio, +1.5 %).
struct StiffnessModuli {
  double c11 = 0, c22 = 0, c12 = 0, c66 = 0, c16 = 0, c26 = 0;  ///< [N/m]
  double affine_c11 = 0, affine_c22 = 0, affine_c12 = 0, affine_c66 = 0;  ///< without relaxation [N/m]
  double bulk = 0.0;     ///< B = (c11 + c22 + 2 c12) / 4 [N/m]
  double shear = 0.0;    ///< orientation average G = (c11 + c22 − 2 c12) / 8 + c66 / 2 [N/m]
  double area = 0.0;     ///< A = L_x × (mean y of the top wall − mean y of the bottom wall) [m²]
  double density = 0.0;  ///< mass of the grains in the network per area [kg/m²]
  double c_l = 0.0;      ///< √((B + G) / ρ) [m/s], the longitudinal speed of the isotropic average
  double c_t = 0.0;      ///< √(G / ρ) [m/s], the transverse one
};
/// `s` is network_stiffness of the same network, grains and law (friction: 3 unknowns per grain).
StiffnessModuli stiffness_moduli(const NetworkStiffness& s, const ContactNetwork& net, const Grains& g, const Box& box,
                                 const HertzMindlin& law);

/// The `count` lowest eigenmodes of D by shift-invert Lanczos about 0 (Spectra, on K's Cholesky
/// factor): ω² ascending, and the mass-weighted eigenvectors ψ (unit norm over the unknowns; the
/// displacement is M^{-1/2} ψ).
struct LowestModes {
  std::vector<double> omega2;  ///< [rad²/s²]
  Eigen::MatrixXd psi;         ///< unknowns × count [1]
  std::vector<double> participation;  ///< (Σ|ψ_g|²)² / (N Σ|ψ_g|⁴) over the grains [1]: 1 extended, 1/N one grain
};
LowestModes lowest_modes(const NetworkStiffness& s, int count);

/// The vibrational density of states D(ω) [s/rad], ∫ D dω = 1 over the unknowns, by the kernel
/// polynomial method: `moments` Chebyshev moments of D scaled into [−1, 1] by the Gershgorin
/// bound, averaged over `vectors` random ±1 vectors (seeded: deterministic), Jackson kernel
/// (resolution ≈ π ω_max² / (2 moments) in ω², so ≈ π ω_max² / (4 moments ω) in ω: coarse at the
/// lowest frequencies, which lowest_modes resolves), evaluated at `points` ω from 0 to ω_max; the
/// part of the kernel below ω² = 0 is not shown.
struct DensityOfStates {
  std::vector<double> omega;  ///< [rad/s]
  std::vector<double> dos;    ///< [s/rad]
  std::vector<double> error;  ///< standard error over the random vectors [s/rad]
  double omega_max = 0.0;     ///< the bound the spectrum was scaled by [rad/s]
  int moments = 0, vectors = 0;
};
DensityOfStates kpm_density_of_states(const NetworkStiffness& s, int moments, int vectors, int points,
                                      std::uint64_t seed);

}  // namespace granwave
