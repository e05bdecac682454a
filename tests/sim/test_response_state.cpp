// ResponseEngine::save_state / restore_state (granwave run --resume): a fresh engine given the
// saved state continues bit for bit, with friction (tangential springs) and across pair-list
// rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "sim/response.h"
#include "sim_test_util.h"

namespace granwave {
namespace {

using test::small_packing;

int central(const Packing& pk) {
  int best = -1;
  double bd = 1e300;
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    if (pk.grains.is_wall[a]) continue;
    const double d = std::hypot(pk.grains.x[a] - 0.5 * pk.box.lx, pk.grains.y[a] - 0.5 * pk.box.ly);
    if (d < bd) bd = d, best = static_cast<int>(a);
  }
  return best;
}

// A force of 2 mN (about 0.6 % of <f>) and a tiny skin, so that the pair list is rebuilt
// several times after the save: the restored list must be the one the run had.
TEST(ResponseState, RestoredEngineContinuesBitForBit) {
  test::SingleThread one;
  const Packing& pk = small_packing(200, 5, true);
  Material m;
  EngineOptions o;
  o.friction = true;
  o.damping = 2e4;
  o.damping_rot = 2e4;
  o.skin = 1e-6 * pk.grains.radius[0];  // tiny skin: rebuilds happen within the steps below
  const PointForce pf{central(pk), 0.0, -2e-3};
  ResponseEngine a(pk.grains, pk.box, m, o);
  a.set_point_force(pf);
  a.compute_forces();
  for (int s = 0; s < 400; ++s) a.step();
  const ResponseEngine::State saved = a.save_state();

  ResponseEngine b(pk.grains, pk.box, m, o);
  b.set_point_force(pf);
  b.compute_forces();
  b.restore_state(saved);
  EXPECT_EQ(b.steps(), 400);
  for (int s = 0; s < 400; ++s) {
    a.step();
    b.step();
  }
  double umax = 0.0;
  for (std::size_t k = 0; k < pk.grains.size(); ++k) umax = std::max(umax, std::hypot(a.ux[k], a.uy[k]));
  EXPECT_GT(umax, 2.0 * o.skin) << "the test must cross pair-list rebuilds (at skin/2)";
  EXPECT_EQ(a.time(), b.time());
  for (std::size_t k = 0; k < pk.grains.size(); ++k) {
    ASSERT_EQ(a.ux[k], b.ux[k]) << k;
    ASSERT_EQ(a.uy[k], b.uy[k]) << k;
    ASSERT_EQ(a.theta[k], b.theta[k]) << k;
    ASSERT_EQ(a.vx[k], b.vx[k]) << k;
    ASSERT_EQ(a.omega[k], b.omega[k]) << k;
  }
  ASSERT_EQ(a.tangential_force(), b.tangential_force());
}

TEST(ResponseState, StateOfAnotherPackingIsRefused) {
  test::SingleThread one;
  const Packing& p1 = small_packing(200, 5, true);
  const Packing& p2 = small_packing(100, 6, true);
  Material m;
  EngineOptions o;
  ResponseEngine a(p1.grains, p1.box, m, o);
  ResponseEngine b(p2.grains, p2.box, m, o);
  EXPECT_THROW(b.restore_state(a.save_state()), InputError);
}

}  // namespace
}  // namespace granwave
