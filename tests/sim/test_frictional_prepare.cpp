// Frictional preparation (sim/frictional_prepare.h): a small frictional packing is in static
// equilibrium with its springs (forces and torques), obeys Coulomb on every contact, and its Z
// falls from the frictionless ~4 towards the frictional isostatic 3 as μ_prep grows; μ_prep = 0
// is the frictionless preparation, untouched.
#include "sim/frictional_prepare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/engine.h"
#include "sim/response.h"
#include "sim/spring_state.h"
#include "sim_test_util.h"

namespace {

using namespace granwave;
using granwave::test::glass;

PackingSpec spec_of(double mu) {
  PackingSpec s;
  s.n_grains = 400;
  s.seed = 3;
  s.walls = false;  // periodic: every grain is mobile, every residual is checked
  s.friction = mu;
  return s;
}

const Packing& packing_of(double mu) {
  static std::map<double, Packing> cache;
  auto it = cache.find(mu);
  if (it == cache.end()) it = cache.emplace(mu, prepare_packing(spec_of(mu), glass())).first;
  return it->second;
}

}  // namespace

// Re-evaluated here from the stored grains and springs with a fresh engine (not the preparation's):
// - force and torque balance: max |F| and max |τ|/R ≤ 1e-10 ⟨f⟩ (packing.force_tolerance, the
//   same rule as the frictionless preparation; at N = 400 and 2e3 N/m the round-off floor
//   1.5·2εL/w is ~1e-12, below it);
// - Coulomb: |f_t| ≤ μ f_n on every contact, to a relative 1e-12 (the cap is applied exactly, so
//   only the re-evaluation's rounding separates them);
// - the pressure within packing.pressure_tolerance of the target.
TEST(FrictionalPrepare, SpringsHoldAStaticEquilibriumWithinCoulomb) {
  for (double mu : {0.3, 1e6}) {
    SCOPED_TRACE(mu);
    const Packing& pk = packing_of(mu);
    const PackingSpec spec = spec_of(mu);
    ASSERT_FALSE(pk.springs.empty());
    Grains g = pk.grains;
    Material m = glass();
    m.friction = mu;
    EngineOptions o;
    o.friction = true;
    o.dt = 1.0;
    Engine e(g, pk.box, m, o);
    e.neighbors().ft = springs_on(e.neighbors(), pk.springs);
    e.compute_forces();
    const double fbar = e.mean_contact_force();
    ASSERT_GT(fbar, 0.0);
    double fmax = 0.0, tmax = 0.0;
    for (std::size_t a = 0; a < g.size(); ++a) {
      fmax = std::max(fmax, std::hypot(g.fx[a], g.fy[a]));
      tmax = std::max(tmax, std::abs(g.torque[a]) / g.radius[a]);
    }
    EXPECT_LE(fmax, spec.force_tolerance * fbar);
    EXPECT_LE(tmax, spec.force_tolerance * fbar);
    const ContactNetwork& pf = e.network();
    int sheared = 0;
    for (std::size_t p = 0; p < pf.fn.size(); ++p) {
      if (pf.fn[p] <= 0.0) continue;
      EXPECT_LE(std::abs(pf.ft[p]), mu * pf.fn[p] * (1.0 + 1e-12));
      sheared += std::abs(pf.ft[p]) > 1e-3 * fbar;
    }
    EXPECT_GT(sheared, 0);  // the springs carry load: the equilibrium is a frictional one
    EXPECT_NEAR(e.pressure(), spec.pressure, spec.pressure_tolerance * spec.pressure);
  }
}

// Z against μ_prep at 2e3 N/m, N = 400 (scatter between seeds ~0.05-0.1 in Z at this N). The
// references: jammed frictionless discs are isostatic at 2d = 4 and exceed it at p > 0 (the
// paper: Z ≈ 4.3 at 2e3 N/m); frictional discs with rotations need only d + 1 = 3 constraints per
// grain, and quasi-static compression with μ → ∞ approaches it (Song, Wang & Makse, Nature 453,
// 629, 2008; Silbert, PRE 74, 2006 in 3D): Z(μ = ∞) in [3, 3.5), and Z falls with μ in between.
TEST(FrictionalPrepare, CoordinationFallsFromFourTowardsThreeWithFriction) {
  const double z0 = packing_of(0.0).stats.z, z03 = packing_of(0.3).stats.z, zinf = packing_of(1e6).stats.z;
  EXPECT_GT(z0, 4.0);
  EXPECT_LT(z03, z0 - 0.1);
  EXPECT_LT(zinf, z03);
  EXPECT_GE(zinf, 3.0);
  EXPECT_LT(zinf, 3.5);
  EXPECT_TRUE(packing_of(0.0).springs.empty());  // frictionless: no spring state
}

// The run takes up the prepared springs (ResponseEngine::set_reference_springs): its forces are
// the change from the reference, written without subtracting the large totals (δ t + f_t,ref
// (t − t_ref), the lever arms' change). Checked against what they must equal, the total forces
// of a plain Engine at x_ref + u with the same springs minus those at x_ref (which balance to
// 1e-10 ⟨f⟩), at a displacement of 1e-3 of the typical overlap: to 1e-6 of the largest change
// (the totals lose ~|F_total| ε / |ΔF| ≈ 1e-13 relative; the margin is for the reference's
// 1e-10 ⟨f⟩ residual against ΔF ~ 1e-3 ⟨f⟩). An engine not told of the springs misses the
// turning of f_t,ref with the normal, ~(f_t/f_n)(w/R) ~ 3e-4 of ΔF here: checked to be off by more
// than 1e-5, so the comparison can tell.
TEST(FrictionalPrepare, RunForcesAreTheChangeFromThePreparedSprings) {
  const double mu = 0.3;
  const Packing& pk = packing_of(mu);
  Material m = glass();
  m.friction = mu;
  EngineOptions o;
  o.friction = true;
  o.dt = 1.0;
  ResponseEngine plain(pk.grains, pk.box, m, o);
  ResponseEngine eng(pk.grains, pk.box, m, o);
  eng.set_reference_springs(pk.springs);
  const double fbar = pk.stats.mean_force;
  double zero = 0.0;
  for (std::size_t a = 0; a < pk.grains.size(); ++a)
    zero = std::max({zero, std::hypot(eng.fx[a], eng.fy[a]), std::abs(eng.torque[a]) / pk.grains.radius[a]});
  EXPECT_EQ(zero, 0.0);  // at u = 0 every change is exactly zero
  // A displacement field of 1e-3 of the typical overlap, deterministic.
  const double w = std::pow(fbar / ((2.0 / 3.0) * HertzMindlin(m).cn() * std::sqrt(pk.grains.radius[0])), 2.0 / 3.0);
  Grains moved = pk.grains;
  for (std::size_t a = 0; a < moved.size(); ++a) {
    eng.ux[a] = 1e-3 * w * std::sin(1.7 * static_cast<double>(a));
    eng.uy[a] = 1e-3 * w * std::cos(2.3 * static_cast<double>(a));
    moved.x[a] = pk.box.wrap_x(moved.x[a] + eng.ux[a]);
    moved.y[a] = pk.box.wrap_y(moved.y[a] + eng.uy[a]);
  }
  plain.ux = eng.ux;
  plain.uy = eng.uy;
  plain.compute_forces();
  eng.compute_forces();
  Grains g0 = pk.grains;
  Engine ref(g0, pk.box, m, o), now(moved, pk.box, m, o);
  ref.neighbors().ft = springs_on(ref.neighbors(), pk.springs);
  now.neighbors().ft = springs_on(now.neighbors(), pk.springs);
  ref.compute_forces();
  now.compute_forces();
  double scale = 0.0, err = 0.0, err_plain = 0.0;
  for (std::size_t a = 0; a < moved.size(); ++a) {
    const double r = moved.radius[a];
    const double d[3] = {moved.fx[a] - g0.fx[a], moved.fy[a] - g0.fy[a], (moved.torque[a] - g0.torque[a]) / r};
    const double e[3] = {eng.fx[a], eng.fy[a], eng.torque[a] / r};
    const double q[3] = {plain.fx[a], plain.fy[a], plain.torque[a] / r};
    for (int c = 0; c < 3; ++c) {
      scale = std::max(scale, std::abs(d[c]));
      err = std::max(err, std::abs(d[c] - e[c]));
      err_plain = std::max(err_plain, std::abs(d[c] - q[c]));
    }
  }
  EXPECT_GT(scale, 1e-4 * fbar);
  EXPECT_LE(err, 1e-6 * scale);
  EXPECT_GT(err_plain, 1e-5 * scale);
}
