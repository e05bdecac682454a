// The external load of the response engine (sim/response.h: set_external_load, Pulse): a load
// on several grains, its time profile evaluated at the time the forces are for, and the work the
// stability check holds the kinetic energy against.
#include <gtest/gtest.h>

#include <cmath>

#include "probes/coarse_grain.h"
#include "probes/response_stress.h"
#include "sim/response.h"
#include "sim/static_solve.h"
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

// ---- the static response to a row source ----

const Packing& walled_packing() { return test::small_packing(400, 7, true); }

/// The force f·cos(2π m (x − x_c)/L_x) downward on every grain of the network within l/2 of the
/// central grain's height (m = 0: uniform).
ExternalLoad row_load(const Packing& pk, const ContactNetwork& net, double l, double f, int m) {
  const int c = test::central_grain(pk);
  const std::vector<std::uint8_t> out = out_of_network(net, pk.grains, pk.rattler);
  ExternalLoad load;
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    if (pk.grains.is_wall[a] || out[a] || !(std::abs(pk.grains.y[a] - pk.grains.y[c]) < 0.5 * l)) continue;
    load.grain.push_back(static_cast<int>(a));
    load.fx.push_back(0.0);
    load.fy.push_back(-f * std::cos(2.0 * M_PI * m * (pk.grains.x[a] - pk.grains.x[c]) / pk.box.lx));
  }
  return load;
}

/// The static solve of `m`'s row load, loaded into an engine that evaluates its linear forces.
struct RowResponse {
  ResponseEngine eng;
  ExternalLoad load;
};

RowResponse static_row(const Packing& pk, double l, double f, int m) {
  Material mat = test::glass();
  ResponseEngine e(pk.grains, pk.box, mat, EngineOptions{});
  ExternalLoad load = row_load(pk, e.reference_network(), l, f, m);
  e.set_external_load(load, Pulse{});
  e.set_linear_response(solve_static_response(e.reference_network(), pk.grains, e.law(), true, load, pk.rattler));
  return {std::move(e), std::move(load)};
}

// Reference: force balance. At equilibrium every force the row pushes arrives in the walls, and
// the linear forces of the refined solve balance to round-off (~1e-16 cond(K)): the walls' sum is
// the total applied force to 1e-8 of it. Across the row, ∫σ_yy dx jumps by the total force (the
// slab's balance, exact per row of coarse-graining cells, to the same 1e-6 as the point force's
// test in test_response.cpp): the mean σ_yy below minus the one above is F/L_x. (Between two
// rigid walls the load splits: compression below, relief above; σ_yy below alone is not F/L_x.)
TEST(ExternalLoad, UniformRowStaticResponseBalancesTheTotalForce) {
  test::SingleThread one;
  const Packing& pk = walled_packing();
  const double l = 0.22e-3, f = 1e-6 * pk.stats.mean_force;
  RowResponse r = static_row(pk, l, f, 0);
  double total = 0.0;
  for (double fy : r.load.fy) total += fy;
  ASSERT_GE(r.load.grain.size(), 5u);
  double bfx, bfy, tfx, tfy;
  r.eng.wall_forces(bfx, bfy, tfx, tfy);
  EXPECT_NEAR(bfy + tfy, total, 1e-8 * std::abs(total));
  EXPECT_NEAR(bfx + tfx, 0.0, 1e-8 * std::abs(total));
  const int c = test::central_grain(pk);
  const auto grid = probes::make_periodic_grid(pk.grains.x[c], pk.grains.y[c], l, pk.box.lx, 0.0, pk.box.ly);
  probes::ResponseStress rs(grid, {}, r.eng);
  const auto field = rs.field(r.eng);
  auto mean_syy = [&](int iy) {  // ∫σ_yy dx / L_x over row iy [N/m]
    double s = 0.0;
    for (int ix = grid.ix_min; ix < grid.ix_min + grid.nx; ++ix) s += field.at(ix, iy).yy * grid.area(ix, iy);
    return s / (l * pk.box.lx);
  };
  const double below = mean_syy(-2), above = mean_syy(2), jump = -total / pk.box.lx;
  EXPECT_NEAR(below - above, jump, 1e-6 * jump);
  EXPECT_GT(below, 0.0);
  EXPECT_LT(above, 0.0);
}

/// The share of the power of uy of the grains within l of `depth` below the central grain that
/// is in Fourier mode m along x (modes 0 .. 8 of L_x), and mode m's cos and sin amplitudes [m].
struct ModeShare {
  double share, cos_amp, sin_amp;
};

ModeShare mode_share(const Packing& pk, const ResponseEngine& e, double l, double depth, int m) {
  const int c = test::central_grain(pk);
  std::vector<double> c_k(9, 0.0), s_k(9, 0.0);
  int n = 0;
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    if (pk.grains.is_wall[a] || !(std::abs(pk.grains.y[a] - (pk.grains.y[c] - depth)) < l)) continue;
    ++n;
    for (int k = 0; k <= 8; ++k) {
      const double ph = 2.0 * M_PI * k * (pk.grains.x[a] - pk.grains.x[c]) / pk.box.lx;
      c_k[k] += e.uy[a] * std::cos(ph);
      s_k[k] += e.uy[a] * std::sin(ph);
    }
  }
  double total = 0.0;
  for (int k = 0; k <= 8; ++k) total += (k == 0 ? 0.5 : 1.0) * (c_k[k] * c_k[k] + s_k[k] * s_k[k]);
  const double pm = (m == 0 ? 0.5 : 1.0) * (c_k[m] * c_k[m] + s_k[m] * s_k[m]);
  return {pm / total, c_k[m] / n, s_k[m] / n};
}

// A cos(2π m x/L_x) row load excites that mode: 2 l below the row, the displacement's profile
// along x is dominated by it. The disorder scatters power into the other modes (the grains'
// stiffness varies along the row by tens of %), and a band of ~30 grains samples x unevenly:
// measured shares 0.93 (m = 1) and 0.91 (m = 2) on this seeded packing, asserted 0.9. The uniform
// load has no cos component: its mode-1 amplitude is 0.007 of its mode-0 one, asserted < 0.05.
TEST(ExternalLoad, CosineRowLoadDrivesItsFourierMode) {
  test::SingleThread one;
  const Packing& pk = walled_packing();
  const double l = 0.22e-3, f = 1e-6 * pk.stats.mean_force;
  for (int m : {1, 2}) {
    RowResponse r = static_row(pk, l, f, m);
    const ModeShare s = mode_share(pk, r.eng, l, 2.0 * l, m);
    RecordProperty("share_m" + std::to_string(m), test::sci(s.share));
    EXPECT_GE(s.share, 0.9) << "m = " << m;
  }
  RowResponse u = static_row(pk, l, f, 0);
  const ModeShare s0 = mode_share(pk, u.eng, l, 2.0 * l, 0), s1 = mode_share(pk, u.eng, l, 2.0 * l, 1);
  RecordProperty("uniform_mode1_over_mode0", test::sci(std::abs(s1.cos_amp / s0.cos_amp)));
  EXPECT_GE(s0.share, 0.9);
  EXPECT_LT(std::abs(s1.cos_amp), 0.05 * std::abs(s0.cos_amp));
}

}  // namespace
}  // namespace granwave
