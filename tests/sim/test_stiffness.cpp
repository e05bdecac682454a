// The stiffness matrix (sim/stiffness.h) against finite differences of the engine's forces:
// K δ = −(F(x+δ) − F(x)) to first order, for the frictionless network and for the Mindlin
// springs with rotations; K symmetric and blind to rigid translations.
#include "sim/stiffness.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "sim/random.h"
#include "sim_test_util.h"

namespace {

using namespace granwave;
using granwave::test::glass;
using granwave::test::small_packing;
using granwave::test::symmetric;

/// Generalised forces of the map's unknowns (fx, fy[, torque]).
Eigen::VectorXd generalised_forces(const Grains& g, const DofMap& map) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(map.size());
  const int k = map.per_grain;
  for (std::size_t a = 0; a < g.size(); ++a) {
    const int d = map.dof[a];
    if (d < 0) continue;
    f[k * d] = g.fx[a];
    f[k * d + 1] = g.fy[a];
    if (k == 3) f[k * d + 2] = g.torque[a];
  }
  return f;
}

/// A random displacement of the unknowns, each component up to `amplitude` [m] (rotations:
/// up to amplitude / R [rad], i.e. the same displacement at the rim).
Eigen::VectorXd random_displacement(const Grains& g, const DofMap& map, double amplitude, std::uint64_t seed) {
  Random rng(seed);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(map.size());
  const int k = map.per_grain;
  for (std::size_t a = 0; a < g.size(); ++a) {
    const int d = map.dof[a];
    if (d < 0) continue;
    u[k * d] = amplitude * symmetric(rng);
    u[k * d + 1] = amplitude * symmetric(rng);
    if (k == 3) u[k * d + 2] = amplitude / g.radius[a] * symmetric(rng);
  }
  return u;
}

/// Relative first-order error ‖F(x+δ) − F(x) + K δ‖ / ‖K δ‖ for displacement shape u scaled by
/// `scale`. Frictionless: positions moved and forces re-evaluated. With the Mindlin springs the
/// slip must go through the integrator, which measures it as (half-step velocity)·dt: every
/// grain is made too heavy (1e30 kg, kg m²) for the kicks to matter, given v = δ/dt, ω = δθ/dt
/// with dt = 1 s, and one step() moves it by exactly δ and loads the springs with that slip.
double first_order_error(const Packing& pk, bool tangential, const Eigen::VectorXd& shape, double scale) {
  Grains g = pk.grains;
  Material mat = glass();
  if (!tangential) mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = tangential;
  opt.dt = 1.0;  // [s] so that velocities are displacements per step
  Engine e(g, pk.box, mat, opt);
  const DofMap map = make_dof_map(e.grains(), tangential);
  const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), e.grains(), e.law(), map, tangential);
  const Eigen::VectorXd f0 = generalised_forces(g, map);
  const Eigen::VectorXd u = scale * shape;
  const int k = map.per_grain;
  for (std::size_t a = 0; a < g.size(); ++a) {
    const int d = map.dof[a];
    if (d < 0) continue;
    if (tangential) {
      g.mass[a] = g.inertia[a] = 1e30;
      g.vx[a] = u[k * d] / opt.dt;
      g.vy[a] = u[k * d + 1] / opt.dt;
      g.omega[a] = u[k * d + 2] / opt.dt;
    } else {
      g.x[a] = e.box().wrap_x(g.x[a] + u[k * d]);
      g.y[a] = e.box().wrap_y(g.y[a] + u[k * d + 1]);
    }
  }
  if (tangential) {
    e.step();
  } else {
    e.compute_forces();
  }
  const Eigen::VectorXd df = generalised_forces(g, map) - f0;
  const Eigen::VectorXd ku = K * u;
  return (df + ku).norm() / ku.norm();
}

}  // namespace

// Reference: finite differences of the engine's forces. The first-order residual is
// second order in |δ|: relative error ∝ |δ|/w with w ≈ 5e-7 m the typical half overlap, so it
// must shrink 10× per decade of |δ| (accepted 6–14: the contact-by-contact mix of curvatures is
// the same at every scale, but round-off, ε f/(k |δ|) ≈ 1e-12·(1e-8 m/|δ|), is not quite zero).
// Amplitudes from a tenth of the smallest half overlap w_min down by two decades keep every
// contact on the same side of opening and below the Coulomb slip μ f_n/k_t ≈ 0.5 w (a fixed
// 1e-8 m reached w_min ≈ 1e-8 m of a packing whose weakest contact carries 2e-3 <f>, where the
// third-order terms of that contact pushed the ratio past 14).
void expect_first_order(bool tangential) {
  const Packing& pk = small_packing(120);
  Grains g = pk.grains;
  Material mat = glass();
  if (!tangential) mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = tangential;
  opt.dt = 1.0;
  Engine e(g, pk.box, mat, opt);
  double w_min = 1e300;
  for (std::size_t p = 0; p < e.neighbors().size(); ++p)
    if (e.network().fn[p] > 0.0)
      w_min = std::min(w_min, e.network().w[p]);
  ASSERT_LT(w_min, 1e300);
  const double top = std::min(1e-8, 0.1 * w_min);
  const DofMap map = make_dof_map(e.grains(), tangential);
  const Eigen::VectorXd shape = random_displacement(g, map, 1.0, 17);
  double previous = 0.0;
  for (double scale : {top, 0.1 * top, 0.01 * top}) {
    const double err = first_order_error(pk, tangential, shape, scale);
    EXPECT_LT(err, 0.5 * scale / 5e-7 * 10.0) << "|δ| ~ " << scale << " m";  // ≲ 5 |δ|/w
    if (previous > 0.0) {
      EXPECT_GT(previous / err, 6.0) << "|δ| ~ " << scale << " m: " << previous << " → " << err;
      EXPECT_LT(previous / err, 14.0) << "|δ| ~ " << scale << " m: " << previous << " → " << err;
    }
    previous = err;
    ::testing::Test::RecordProperty((tangential ? "err_t_" : "err_") + granwave::test::sci(scale), granwave::test::sci(err));
  }
}

TEST(Stiffness, FrictionlessMatchesFiniteDifferencesOfTheForces) { expect_first_order(false); }
TEST(Stiffness, MindlinWithRotationsMatchesFiniteDifferencesOfTheForces) { expect_first_order(true); }

// K is the Hessian of an energy: symmetric. Reference: Kᵀ. Tolerance 1e-14 max|K|: entries
// are sums of the same few products in possibly different orders. A rigid translation costs
// nothing in a periodic box: K·(1,0,1,0,…) = 0, to round-off 1e-12 max|K| × √dofs.
TEST(Stiffness, SymmetricAndTranslationInvariant) {
  const Packing& pk = small_packing(120);
  for (bool tangential : {false, true}) {
    Grains g = pk.grains;
    Material mat = glass();
    EngineOptions opt;
    opt.friction = tangential;
    opt.dt = 1.0;
    Engine e(g, pk.box, mat, opt);
    const DofMap map = make_dof_map(e.grains(), tangential);
    const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), e.grains(), e.law(), map, tangential);
    const Eigen::MatrixXd dense = Eigen::MatrixXd(K);
    const double kmax = dense.cwiseAbs().maxCoeff();
    ASSERT_GT(kmax, 0.0);
    EXPECT_LE((dense - dense.transpose()).cwiseAbs().maxCoeff(), 1e-14 * kmax) << "tangential " << tangential;
    for (int dir = 0; dir < 2; ++dir) {
      Eigen::VectorXd t = Eigen::VectorXd::Zero(map.size());
      for (int d = 0; d < map.count; ++d) t[map.per_grain * d + dir] = 1.0;
      EXPECT_LE((dense * t).cwiseAbs().maxCoeff(), 1e-12 * kmax * std::sqrt(map.size()))
          << "tangential " << tangential << " direction " << dir;
    }
    // Positive semi-definite at a stable equilibrium: no eigenvalue below −round-off.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (dense + dense.transpose()));
    EXPECT_GE(es.eigenvalues().minCoeff(), -1e-10 * kmax) << "tangential " << tangential;
  }
}

// max_frequency_bound (Gershgorin on M^{-1/2} K M^{-1/2}) bounds the highest normal-mode
// frequency of the contact network from above. Reference: the exact ω_max from a dense
// eigen-decomposition (N = 120: 240 or 360 unknowns). It must be ≥ ω_max (to round-off,
// 1e-12) and not uselessly loose (≤ 3 ω_max; Gershgorin sums |entries| of a row, a few times
// the largest eigenvalue for coordination ≈ 4).
TEST(Stiffness, FrequencyBoundIsAnUpperBound) {
  const Packing& pk = small_packing(120);
  for (bool tangential : {false, true}) {
    Grains g = pk.grains;
    Material mat = glass();
    EngineOptions opt;
    opt.friction = tangential;
    opt.dt = 1.0;
    Engine e(g, pk.box, mat, opt);
    const DofMap map = make_dof_map(e.grains(), tangential);
    const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_stiffness(e.network(), e.grains(), e.law(), map, tangential));
    Eigen::VectorXd inv_sqrt_m(map.size());
    for (std::size_t a = 0; a < g.size(); ++a) {
      const int d = map.dof[a];
      if (d < 0) continue;
      for (int c = 0; c < map.per_grain; ++c)
        inv_sqrt_m[map.per_grain * d + c] = 1.0 / std::sqrt(c == 2 ? g.inertia[a] : g.mass[a]);
    }
    const Eigen::MatrixXd D = inv_sqrt_m.asDiagonal() * K * inv_sqrt_m.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (D + D.transpose()), Eigen::EigenvaluesOnly);
    const double omega_max = std::sqrt(es.eigenvalues().maxCoeff());
    const double bound = max_frequency_bound(e.network(), e.grains(), e.law(), tangential);
    EXPECT_GE(bound, omega_max * (1 - 1e-12)) << "tangential " << tangential;
    EXPECT_LE(bound, 3.0 * omega_max) << "tangential " << tangential;
    ::testing::Test::RecordProperty(tangential ? "bound_over_omega_t" : "bound_over_omega",
                                    granwave::test::sci(bound / omega_max));
    // FIRE's step limit comes from the pair frequency: how far below the network's ω_max it is.
    if (!tangential)
      ::testing::Test::RecordProperty("pair_over_network_omega", granwave::test::sci(e.max_pair_frequency() / omega_max));
  }
}
