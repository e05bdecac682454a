// The external load of the response engine (sim/response.h: set_external_load, Pulse): a load
// on several grains, its time profile evaluated at the time the forces are for, and the work the
// stability check holds the kinetic energy against.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/response.h"
#include "sim_test_util.h"

namespace granwave {
namespace {

double ricker(double fc, double t) {
  const double tau = t - 1.5 / fc, a = M_PI * M_PI * fc * fc * tau * tau;
  return (1.0 - 2.0 * a) * std::exp(-a);
}

TEST(Pulse, IsTheStepOrTheRickerWavelet) {
  EXPECT_EQ(Pulse{}.at(0.0), 1.0);
  EXPECT_EQ(Pulse{}.at(3.0), 1.0);
  const Pulse p{2e5};
  // Its peak 1 at t = 1.5/f_c, its zeros at τ = ±1/(√2 π f_c), ≈ 0 at t = 0 (−43 e^{−9π²/4}).
  EXPECT_DOUBLE_EQ(p.at(1.5 / 2e5), 1.0);
  EXPECT_NEAR(p.at(1.5 / 2e5 + 1.0 / (std::sqrt(2.0) * M_PI * 2e5)), 0.0, 1e-15);
  EXPECT_LT(std::abs(p.at(0.0)), 2e-8);
  for (double t = 0.0; t < 3e-5; t += 1.7e-7) EXPECT_NEAR(p.at(t), ricker(2e5, t), 1e-15) << "t = " << t;
}

/// Two grains far apart: no contact, so every force on them is the external load.
struct Lone {
  Grains g;
  Box box;
};

Lone two_free_grains() {
  Lone l;
  l.box.lx = l.box.ly = 1e-2;
  l.g.add(2e-3, 5e-3, 1e-4, 2500.0);
  l.g.add(7e-3, 5e-3, 1e-4, 2500.0);
  return l;
}

EngineOptions undamped(double dt) {
  EngineOptions o;
  o.dt = dt;
  o.damping = o.damping_rot = 0.0;
  return o;
}

// The force history is the formula at the sampled times (the time the forces are for: after
// step k, t = k dt), and without damping the integrated work equals the kinetic energy the load
// gave (work–energy theorem; velocity Verlet's half-step velocity and the trapezoid's mean force
// differ by O(dt²) per step, and the pulse changes by < 3 % over one of its 200 steps a period:
// measured below 1e-14 of the peak kinetic energy, asserted 1e-10).
TEST(ExternalLoad, PulseForceIsTheFormulaAtEachStepAndItsWorkTheKineticEnergy) {
  test::SingleThread one;
  const Lone l = two_free_grains();
  const double dt = 5e-8, fc = 1e5;  // [s], [Hz]: 2 periods of the pulse span 400 steps
  ResponseEngine eng(l.g, l.box, test::glass(), undamped(dt));
  eng.set_external_load({{0, 1}, {1e-6, 0.0}, {-2e-6, 3e-6}}, Pulse{fc});
  double peak_ke = 0.0;
  for (int k = 1; k <= 600; ++k) {
    eng.step(1);
    const double p = ricker(fc, eng.time());
    ASSERT_NEAR(eng.time(), k * dt, 1e-12 * k * dt);
    EXPECT_NEAR(eng.fx[0], 1e-6 * p, 1e-18) << "step " << k;
    EXPECT_NEAR(eng.fy[0], -2e-6 * p, 1e-18) << "step " << k;
    EXPECT_NEAR(eng.fy[1], 3e-6 * p, 1e-18) << "step " << k;
    EXPECT_EQ(eng.fx[1], 0.0);
    peak_ke = std::max(peak_ke, eng.kinetic_energy());
  }
  EXPECT_GT(peak_ke, 0.0);
  EXPECT_NEAR(eng.work_done(), eng.kinetic_energy(), 1e-10 * peak_ke);
}

// A load on one grain as a step runs the point force's dynamics: the same bits.
TEST(ExternalLoad, StepOnOneGrainIsThePointForce) {
  test::SingleThread one;
  const Packing& pk = test::small_packing(120, 3, true);
  const int c = test::central_grain(pk);
  EngineOptions o;
  o.dt = 0.05 * ResponseEngine(pk.grains, pk.box, test::glass(), o).stability_bound();
  ResponseEngine point(pk.grains, pk.box, test::glass(), o), load(pk.grains, pk.box, test::glass(), o);
  point.set_point_force({c, 1e-7, -3e-7});
  point.compute_forces();
  load.set_external_load({{c}, {1e-7}, {-3e-7}}, Pulse{});
  point.step(300);
  load.step(300);
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    ASSERT_EQ(point.ux[a], load.ux[a]) << a;
    ASSERT_EQ(point.uy[a], load.uy[a]) << a;
  }
  EXPECT_EQ(point.work_done(), load.work_done());
}

}  // namespace
}  // namespace granwave
