// FIRE at fixed box (sim/relax.h relax_fire), on its own: the preparation uses it only to bring a
// packing near the enthalpy Newton (tests/sim/test_prepare.cpp), which hides what FIRE itself
// promises.
#include "sim/relax.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/engine.h"
#include "sim_test_util.h"

namespace granwave {
namespace {

using test::glass;
using test::SingleThread;
using test::small_packing;

// A jammed packing shaken by up to 1 % of the small radius (its force balance is then off by far
// more than the tolerance: checked) relaxes again:
// - converged, with every mobile grain's net force below the tolerance 1e-6 ⟨f⟩ of the packing,
//   and the reported residual is the engine's own;
// - FIRE descends the energy: the potential energy at the end is below the shaken state's;
// - no step moves a grain more than max_move, so no grain ends farther from its shaken place than
//   steps x max_move.
TEST(RelaxFire, ReturnsAShakenPackingToEquilibriumDownhill) {
  SingleThread one;
  const Packing& pk = small_packing(100, 4);
  Grains g = pk.grains;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r_small = *std::min_element(g.radius.begin(), g.radius.end());
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    g.x[a] = std::fmod(g.x[a] + 0.01 * r_small * u(rng) + pk.box.lx, pk.box.lx);
    g.y[a] = std::fmod(g.y[a] + 0.01 * r_small * u(rng) + pk.box.ly, pk.box.ly);
  }
  const Grains shaken = g;
  Material mat = glass();
  mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = false;
  Engine e(g, pk.box, mat, opt);
  e.compute_forces();
  const double e0 = e.potential_energy();
  const double tol = 1e-6 * pk.stats.mean_force;
  ASSERT_GT(e.max_residual_force(), 100 * tol);  // the shake did unbalance it
  const double max_move = 1e-3 * r_small;
  const RelaxResult r = relax_fire(e, tol, 200000, max_move);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.max_residual, tol);
  e.compute_forces();
  EXPECT_NEAR(e.max_residual_force(), r.max_residual, 1e-9 * tol);
  EXPECT_LT(e.potential_energy(), e0);
  double farthest = 0;
  for (std::size_t a = 0; a < g.size(); ++a)
    farthest = std::max(farthest, std::hypot(pk.box.dx(shaken.x[a], g.x[a]), pk.box.dy(shaken.y[a], g.y[a])));
  EXPECT_LE(farthest, static_cast<double>(r.iterations) * max_move * (1 + 1e-12));
  RecordProperty("iterations", static_cast<int>(r.iterations));
}

// The servo's slope, relaxed_bulk_modulus, against what it stands for: B = −A dp/dA of the
// packing relaxed at each box. Reference: finite differences of relaxed states, the packing at
// 2e3 N/m strained isotropically by ±δ (δ = 1e-6: grains move ~3e-9 m, far below the typical
// half overlap ~5e-7 m, so the contact network stays), relaxed at fixed box with FIRE to
// 1e-9 ⟨f⟩, B_fd = −A (p₊ − p₋) / (A₊ − A₋). Tolerance 1 %: the difference is exact to O(δ²) for
// a fixed network, and p is read to ~1e-9 of itself against a change of ~5e-4 of it (B/p ≈ 125).
// Also below the affine modulus (every grain following the strain): relaxation only softens.
TEST(RelaxedBulkModulus, MatchesFiniteDifferencesOfRelaxedStates) {
  SingleThread one;
  const Packing& pk = small_packing(300, 3);
  Material mat = glass();
  mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = false;
  auto relaxed_pressure = [&](double strain, double& area) {
    Grains g = pk.grains;
    Box box = pk.box;
    for (std::size_t a = 0; a < g.size(); ++a) {
      g.x[a] *= 1.0 + strain;
      g.y[a] *= 1.0 + strain;
    }
    box.lx *= 1.0 + strain;
    box.ly *= 1.0 + strain;
    Engine e(g, box, mat, opt);
    const RelaxResult r = relax_fire(e, 1e-9 * pk.stats.mean_force, 2000000, 1e-3 * 0.09e-3);
    EXPECT_TRUE(r.converged) << "strain " << strain;
    area = box.area();
    return e.pressure();
  };
  Grains g = pk.grains;
  Engine e(g, pk.box, mat, opt);
  const double b = relaxed_bulk_modulus(e);
  const double delta = 1e-6;
  double a_plus = 0.0, a_minus = 0.0;
  const double p_plus = relaxed_pressure(delta, a_plus), p_minus = relaxed_pressure(-delta, a_minus);
  const double b_fd = -pk.box.area() * (p_plus - p_minus) / (a_plus - a_minus);
  EXPECT_NEAR(b, b_fd, 1e-2 * b_fd);
  // Affine: the same strain without relaxation, −A dp/dA from the forces at the strained boxes.
  auto affine_pressure = [&](double strain) {
    Grains ga = pk.grains;
    Box box = pk.box;
    for (std::size_t a = 0; a < ga.size(); ++a) {
      ga.x[a] *= 1.0 + strain;
      ga.y[a] *= 1.0 + strain;
    }
    box.lx *= 1.0 + strain;
    box.ly *= 1.0 + strain;
    Engine ea(ga, box, mat, opt);
    return ea.pressure();
  };
  const double b_affine = -pk.box.area() * (affine_pressure(delta) - affine_pressure(-delta)) / (a_plus - a_minus);
  EXPECT_LT(b, b_affine);
  RecordProperty("B_over_p", granwave::test::sci(b / pk.stats.pressure));
  RecordProperty("B_over_B_affine", granwave::test::sci(b / b_affine));
}

}  // namespace
}  // namespace granwave
