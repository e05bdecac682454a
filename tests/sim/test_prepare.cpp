// Preparation (sim/prepare.h): a small packing meets its pressure and force tolerances with
// physically sensible φ and Z (the paper's numbers), is reproducible bit for bit, and its
// frozen walls hold an equilibrium that freezing did not disturb.
#include "sim/prepare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/engine.h"
#include "sim/relax.h"
#include "sim_test_util.h"

namespace {

using namespace granwave;
using granwave::test::glass;
using granwave::test::small_packing;
using granwave::test::SingleThread;

PackingSpec tiny_spec(int n, std::uint64_t seed) {
  PackingSpec s;
  s.n_grains = n;
  s.seed = seed;
  return s;
}

}  // namespace

// N = 1000 at p = 2e3 N/m, periodic (no walls), everything re-measured here from the grains.
// References and tolerances:
// - pressure: the target, |p − p_t| < 1e-3 p_t, the preparation's own stopping rule (DESIGN
//   §3); p recomputed by hand from the contact virial, p = Σ f_n r / (2A).
// - force balance: max residual ≤ 1e-10 ⟨f⟩, the stopping rule (DESIGN §3: the reference state
//   must be far closer to equilibrium than the 1e-6 ⟨f⟩ perturbation).
// - φ and Z: the paper (Gland, Wang & Makse) reports φ ≈ 0.860 and Z ≈ 4.3 at 2e3 N/m for
//   far larger samples. With N = 1000 sample-to-sample scatter is ~0.005 in φ and ~0.1 in Z,
//   and the paper reads them off a figure, so we accept φ ∈ [0.82, 0.88] (above random close
//   packing of bidisperse discs, ≈ 0.84, minus the scatter; below any crystal-like order) and
//   Z ∈ (4, 4.8) without rattlers: above the isostatic 2d = 4 that a jammed frictionless
//   packing must exceed at p > 0, and well below where p^{0.27} scaling would put p = 2e3.
TEST(Prepare, ReachesPressureAndForceToleranceWithPaperLikePhiAndZ) {
  const Packing& pk = small_packing(1000);
  ASSERT_EQ(pk.grains.size(), 1000u);
  ASSERT_TRUE(pk.box.periodic_y);
  Grains g = pk.grains;
  Material mat = glass();
  mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = false;
  opt.dt = 1.0;
  Engine e(g, pk.box, mat, opt);
  const ContactNetwork& pf = e.network();
  double virial = 0.0, fsum = 0.0;
  int contacts = 0;
  for (std::size_t p = 0; p < pf.fn.size(); ++p)
    if (pf.fn[p] > 0.0) {
      virial += pf.fn[p] * pf.r[p];
      fsum += pf.fn[p];
      ++contacts;
    }
  const double p_hand = virial / (2.0 * pk.box.area());
  const double p_target = 2e3;
  EXPECT_LT(std::abs(p_hand - p_target), 1e-3 * p_target) << "p = " << p_hand << " N/m";
  EXPECT_NEAR(e.pressure(), p_hand, 1e-12 * p_hand);
  EXPECT_NEAR(pk.stats.pressure, p_hand, 1e-12 * p_hand);
  const double mean_f = fsum / contacts;
  EXPECT_LE(e.max_residual_force(), 1e-10 * mean_f) << "residual " << e.max_residual_force() / mean_f << " <f>";

  double disc_area = 0.0;
  for (double r : g.radius) disc_area += M_PI * r * r;
  const double phi = disc_area / pk.box.area();
  EXPECT_GE(phi, 0.82);
  EXPECT_LE(phi, 0.88);
  EXPECT_NEAR(pk.stats.phi, phi, 1e-12);

  // Z by hand: force-bearing contacts among non-rattlers; rattlers as marked by the preparation,
  // checked to be consistent (a non-rattler has ≥ 2 contacts with other non-rattlers).
  ASSERT_EQ(pk.rattler.size(), g.size());
  std::vector<int> deg(g.size(), 0);
  for (std::size_t p = 0; p < pf.fn.size(); ++p) {
    const int a = e.neighbors().i[p], b = e.neighbors().j[p];
    if (pf.fn[p] > 0.0 && !pk.rattler[a] && !pk.rattler[b]) {
      ++deg[a];
      ++deg[b];
    }
  }
  long ends = 0;
  int kept = 0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (pk.rattler[a]) continue;
    EXPECT_GE(deg[a], 2) << "grain " << a;
    ends += deg[a];
    ++kept;
  }
  const double z = static_cast<double>(ends) / kept;
  EXPECT_GT(z, 4.0);
  EXPECT_LT(z, 4.8);
  EXPECT_NEAR(pk.stats.z, z, 1e-12);
  EXPECT_LT(pk.stats.rattlers, 0.15 * 1000) << "rattlers";
  RecordProperty("phi", granwave::test::sci(phi));
  RecordProperty("z", granwave::test::sci(z));
}

// Reference: the same spec and seed give the same packing bit for bit (positions compared
// with ==); another seed gives another packing. (That the thread count changes nothing is
// checked on the engine, Engine.BitIdenticalForAnyThreadCount: the preparation's only
// parallel code is the engine's.)
TEST(Prepare, DeterministicForASeedAndDifferentForAnother) {
  SingleThread one;
  const PackingSpec spec = tiny_spec(150, 3);
  const Packing a = prepare_packing(spec, glass());
  const Packing b = prepare_packing(spec, glass());
  ASSERT_EQ(a.grains.size(), b.grains.size());
  EXPECT_EQ(a.box.lx, b.box.lx);
  EXPECT_EQ(a.box.ly, b.box.ly);
  int differ = 0;
  for (std::size_t i = 0; i < a.grains.size(); ++i)
    differ += !(a.grains.x[i] == b.grains.x[i] && a.grains.y[i] == b.grains.y[i] &&
                a.grains.radius[i] == b.grains.radius[i] && a.grains.is_wall[i] == b.grains.is_wall[i]);
  EXPECT_EQ(differ, 0) << "grains differ between two runs of the same seed";
  EXPECT_EQ(a.stats.pressure, b.stats.pressure);

  const Packing c = prepare_packing(tiny_spec(150, 4), glass());
  ASSERT_EQ(c.grains.size(), a.grains.size());
  int same = 0;
  for (std::size_t i = 0; i < a.grains.size(); ++i) same += a.grains.x[i] == c.grains.x[i];
  EXPECT_LT(same, 5) << "another seed should give another packing";
  EXPECT_NE(a.box.lx, c.box.lx);
}

// Walls of frozen grains hold. A packing with walls (N = 400) is run with the scene's damping
// (γ = γ_r = 2e4 /s) and friction μ = 0.3 switched on, no perturbation, for ~300 contact periods.
// References and tolerances:
// - wall grains are never integrated: positions bit-identical (==).
// - freezing changes no interior force (prepare.h): the interior forces equal those of the same
//   grains in the periodic box before the walls, to 1e-13 ⟨f⟩ (the same products summed in the
//   same order; the bound only allows a different rounding of dy).
// - equilibrium: max residual ≤ 1e-9 ⟨f⟩ all along (the preparation leaves ≤ 1e-10 ⟨f⟩; 10×
//   head-room for the tangential springs loaded by the residual motion).
// - interior grains stay between the walls and hardly move: the residual 1e-10 ⟨f⟩ over the
//   contact stiffness is ~1e-16 m; bound 1e-6 R_small.
TEST(Prepare, FrozenWallsHoldTheEquilibrium) {
  SingleThread one;
  const Packing& pk = small_packing(400, 2, true);
  ASSERT_FALSE(pk.box.periodic_y);
  Grains g = pk.grains;
  int walls = 0;
  for (auto w : g.is_wall) walls += w;
  ASSERT_GT(walls, 20);
  ASSERT_LT(walls, 200);

  // The same grains, all mobile, periodic: the forces the interior had before freezing.
  Grains free = pk.grains;
  std::fill(free.is_wall.begin(), free.is_wall.end(), 0);
  Box periodic = pk.box;
  periodic.periodic_y = true;
  Material mat = glass();
  mat.friction = 0.0;
  EngineOptions fopt;
  fopt.friction = false;
  fopt.dt = 1.0;
  Engine before(free, periodic, mat, fopt);
  const double mean_f = before.mean_contact_force();

  mat.friction = 0.3;
  EngineOptions opt;
  opt.friction = true;
  opt.damping = 2e4;
  opt.damping_rot = 2e4;
  Engine e(g, pk.box, mat, opt);
  double ymin_wall = pk.box.ly, ymax_wall = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) {
      ymin_wall = std::min(ymin_wall, g.y[a]);
      ymax_wall = std::max(ymax_wall, g.y[a]);
      continue;
    }
    EXPECT_NEAR(g.fx[a], free.fx[a], 1e-13 * mean_f) << "grain " << a;
    EXPECT_NEAR(g.fy[a], free.fy[a], 1e-13 * mean_f) << "grain " << a;
  }
  EXPECT_LE(e.max_residual_force(), 1e-10 * mean_f);

  const Grains start = g;
  double worst_residual = 0.0;
  e.run(3000, 100, [&](long) { worst_residual = std::max(worst_residual, e.max_residual_force()); });
  EXPECT_LE(worst_residual, 1e-9 * mean_f) << "residual " << worst_residual / mean_f << " <f>";
  double worst_move = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) {
      EXPECT_EQ(g.x[a], start.x[a]) << "wall grain " << a;
      EXPECT_EQ(g.y[a], start.y[a]) << "wall grain " << a;
      continue;
    }
    EXPECT_GT(g.y[a], ymin_wall) << "grain " << a;
    EXPECT_LT(g.y[a], ymax_wall) << "grain " << a;
    worst_move = std::max(worst_move, std::hypot(e.box().dx(start.x[a], g.x[a]), g.y[a] - start.y[a]));
  }
  EXPECT_LE(worst_move, 1e-6 * 0.09e-3);
  RecordProperty("max_residual_rel", granwave::test::sci(worst_residual / mean_f));
}

// The enthalpy Newton (sim/relax.h) moves a packing in equilibrium at 2e3 N/m to 2.4e3 N/m, the
// box and the grains together. References and tolerances:
// - the target pressure to 1e-9 of itself and the residual to 1e-10 ⟨f⟩ (both far inside the
//   preparation's own 1e-3 and 1e-10; the round-off floor of a contact force here is ~1e-11 ⟨f⟩).
// - within 15 iterations: Newton with the exact Hessian converges quadratically, so a 20 %
//   change in p (a strain ~2e-4, a few contacts made or lost) takes a handful of steps; a servo
//   that rescales the box at fixed positions and relaxes at fixed box (the preparation before)
//   converges linearly and needs ~3 outer steps of hundreds of FIRE steps each.
// - the box shrank (a higher pressure is a denser packing), and no wall grain exists to move.
TEST(Prepare, EnthalpyNewtonMovesAPackingToAnotherPressure) {
  SingleThread one;
  const Packing& pk = small_packing(300, 5);
  Grains g = pk.grains;
  Material mat = glass();
  mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = false;
  opt.dt = 1.0;
  Engine e(g, pk.box, mat, opt);
  const double target = 2.4e3;  // [N/m]
  const double tol_f = 1e-10 * pk.stats.mean_force * std::pow(target / 2e3, 2.0 / 3.0);  // ⟨f⟩ ∝ p^{2/3}
  const RelaxResult r = relax_enthalpy(e, target, tol_f, 1e-9, 40);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 15);
  EXPECT_NEAR(e.pressure(), target, 1e-9 * target);
  EXPECT_LE(e.max_residual_force(), 1e-10 * e.mean_contact_force())
      << "residual " << e.max_residual_force() / e.mean_contact_force() << " <f>";
  EXPECT_LT(e.box().lx, pk.box.lx);
  EXPECT_NEAR(e.box().ly / e.box().lx, pk.box.ly / pk.box.lx, 1e-12);  // isotropic
  RecordProperty("iterations", static_cast<int>(r.iterations));
}

// Low pressure, near jamming, where the servo has most to do: N = 300 at 2e1 N/m. References:
// the target to the preparation's 1e-3; the residual to 1e-10 ⟨f⟩ or the round-off floor of a
// contact force, 3 ε L / w (positions stored to ε L, prepare.h), whichever is larger; still jammed:
// Z > 4 (isostatic) without the rattlers, and rattlers marked.
TEST(Prepare, ReachesALowPressureNearJamming) {
  const Packing& pk = small_packing(300, 2, false, 2e1);
  const double p_target = 2e1;
  EXPECT_LT(std::abs(pk.stats.pressure - p_target), 1e-3 * p_target) << "p = " << pk.stats.pressure << " N/m";
  const double r_mean = 0.5 * (0.09e-3 + 0.11e-3);
  const double w = overlap_ratio(pk.stats.mean_force, r_mean, glass()) * r_mean;  // typical half overlap [m]
  const double floor = 3.0 * std::numeric_limits<double>::epsilon() * std::max(pk.box.lx, pk.box.ly) / w;
  EXPECT_LE(pk.stats.max_residual_rel, std::max(1e-10, floor));
  EXPECT_GT(pk.stats.z, 4.0);
  EXPECT_GT(pk.stats.rattlers, 0);
  RecordProperty("phi", granwave::test::sci(pk.stats.phi));
  RecordProperty("z", granwave::test::sci(pk.stats.z));
}

// Each phase of the preparation is timed (PackingStats, written to /stats): the phases that
// always run took some time, none is negative, and together they fit in the whole. Their work is
// counted too (the seconds depend on the machine's load, the counts do not): the compression
// relaxed a gas compressed to packing.start_fraction, far out of balance, so it took FIRE steps;
// the residual FIRE hands over (1e-3 of the target's force scale) is far above 1e-10 <f>, so the
// Newton iterated; and the same spec and seed count the same work (deterministic).
TEST(Prepare, TimesEachPhase) {
  const PackingStats& s = small_packing(1000).stats;
  EXPECT_GT(s.compress_seconds, 0.0);
  EXPECT_GT(s.newton_seconds, 0.0);
  EXPECT_GE(s.gas_seconds, 0.0);
  EXPECT_GE(s.servo_seconds, 0.0);
  EXPECT_LE(s.gas_seconds + s.compress_seconds + s.servo_seconds + s.newton_seconds, s.wall_seconds);
  EXPECT_GT(s.compress_fire_steps, 0);
  EXPECT_GE(s.servo_fire_steps, 0);
  EXPECT_GT(s.newton_iterations, 0);
  PackingSpec spec;
  spec.n_grains = 1000;
  spec.walls = false;
  SingleThread one;
  const PackingStats again = prepare_packing(spec, glass()).stats;
  EXPECT_EQ(again.compress_fire_steps, s.compress_fire_steps);
  EXPECT_EQ(again.servo_fire_steps, s.servo_fire_steps);
  EXPECT_EQ(again.newton_iterations, s.newton_iterations);
}

// Behaviour: a prepared packing is in spatial order (rows of 2 R_max from the bottom, each from
// left to right), so that neighbours have nearby indices: a grain's contacts then lie within a
// few rows' worth of indices, not anywhere in the packing. Before, the order was the random
// gas's, and a static split of the grains over two threads gave each thread half its neighbours'
// data in the other core's cache (2 threads ran slower than 1).
TEST(Prepare, GrainsAreInSpatialOrder) {
  const Packing& pk = small_packing(1000);
  const Grains& g = pk.grains;
  double rmax = 0.0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  const std::vector<std::size_t> order = spatial_order(g, pk.box);
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k) << "grain " << k << " out of order";
  // Neighbours' index distance: within the grains of about three rows (a row holds Lx / (2 R_mean)
  // grains; its neighbours are in the rows above and below), modulo N in this box periodic in y,
  // where the top row touches the bottom one.
  Grains copy = g;
  EngineOptions o;
  o.dt = 1.0;
  Engine e(copy, pk.box, glass(), o);
  const double row = pk.box.lx / (0.09e-3 + 0.11e-3);
  const long n = static_cast<long>(g.size());
  for (std::size_t p = 0; p < e.neighbors().size(); ++p) {
    const long d = std::abs(static_cast<long>(e.neighbors().j[p]) - e.neighbors().i[p]);
    EXPECT_LE(std::min(d, n - d), 3.0 * row + 2.0) << "pair " << p;
  }
}
