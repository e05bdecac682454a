#pragma once
/// The stiffness matrix of the contact network: the Hessian of the elastic energy about the
/// current state. The same operator serves the Newton relaxation of the preparation and the
/// static response K u = f (DESIGN §3).
#include <Eigen/Sparse>
#include <vector>

#include "sim/contact_network.h"

namespace granwave {

/// Maps mobile grains to matrix unknowns: grain g owns rows dof[g]·k … (k per grain), −1 if not
/// an unknown. A wall grain is fixed (its contacts are springs to a fixed point); a dropped grain
/// (a rattler, or one with no contact) is out of the network with all its contacts.
struct DofMap {
  std::vector<int> dof;              ///< index of the grain's first unknown / per_grain, or −1
  std::vector<std::uint8_t> dropped; ///< 1 = out of the network with its contacts; empty = none
  int per_grain = 2;                 ///< 2 (x, y) or 3 (x, y, θ)
  int count = 0;                     ///< number of mobile grains in the map
  int size() const { return count * per_grain; }
  bool is_dropped(int a) const { return !dropped.empty() && dropped[a]; }
};

/// Every mobile (non-wall) grain is an unknown, except the grains in `drop`, which leave the
/// network together with their contacts. The unknowns are numbered in the grains' `order` (a
/// permutation of all grains, e.g. a fill-reducing one), else by grain index.
DofMap make_dof_map(const Grains& g, bool with_rotation, const std::vector<std::uint8_t>* drop = nullptr,
                    const std::vector<int>* order = nullptr);

/// Hessian of the contact energy of the network `net` of the grains `g` under `law`, at its pair
/// geometry, for the unknowns of `map`, over the touching pairs of which neither grain is
/// dropped; compressed columns, both triangles, each 2×2 (3×3) block of a grain pair stored whole
/// (zeros included).
/// Normal part per touching pair (n from a to b, k_n = −df_n/dr, f_n ≥ 0):
///   H_bb = k_n n nᵀ − (f_n / r)(I − n nᵀ),  H_ab = −H_bb
/// With `tangential`, Mindlin springs k_t on the relative displacement of the contact points,
/// including rotations when the map has 3 unknowns per grain (the sticking, linear regime).
Eigen::SparseMatrix<double> assemble_stiffness(const ContactNetwork& net, const Grains& g, const HertzMindlin& law,
                                               const DofMap& map, bool tangential);

/// The network under a uniform strain ε = [[exx, exy], [exy, eyy]] [1] applied to every grain,
/// walls included, with no rotation: a pair's relative displacement is ε b, b = r n its branch
/// vector a → b (periodic images included, so the strain also stretches the period). Its elastic
/// energy to second order, ½ Σ vᵀ H v over the pairs of assemble_stiffness's Hessian H, and that
/// energy's gradient on the unknowns of `map` (the force the affine field leaves on the mobile
/// grains; relaxing them by K u = −gradient gives the non-affine part). The network has no pair of
/// two wall grains.
struct AffineLoad {
  Eigen::VectorXd gradient;  ///< ∂E/∂u on the unknowns of the map [N; N·m for rotations]
  double energy = 0.0;       ///< [J]
};
AffineLoad affine_strain_load(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, const DofMap& map,
                              bool tangential, double exx, double eyy, double exy);

/// Upper bound on the highest angular frequency of the contact network [rad/s]: Gershgorin's
/// bound on the mass-weighted stiffness M^{-1/2} K M^{-1/2}, with tangential springs and
/// rotations when `friction`. Rotations are the stiffest modes of a frictional packing (the
/// inertia 2/5 m R² is small), so a timestep from the normal pair frequency alone is unstable.
double max_frequency_bound(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, bool friction);

/// The timestep run.dt_safety stands for, computed here and nowhere else [s]:
/// dt = dt_safety · 2π / ω_max, ω_max the bound above for the physics (`friction`: tangential
/// springs and rotations). Velocity Verlet is stable for ω dt < 2, so for every dt_safety < 1/π.
double safe_timestep(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, bool friction,
                     double dt_safety);

}  // namespace granwave
