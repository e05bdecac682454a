// The normal contact dashpot (run.normal_dashpot, EngineOptions::normal_dashpot) in both engines,
// against the restitution of a head-on collision of two grains, and in a packing's response.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "run/stages.h"
#include "io/h5.h"
#include "run/scene.h"
#include "sim/engine.h"
#include "sim/response.h"
#include "sim_test_util.h"
#include "../scratch_dir.h"

namespace granwave {
namespace {

// Reference: a Hertz contact with a dashpot at a fraction ζ of critical for its current stiffness,
// m δ'' = −f_n(δ) − 2ζ √(k(δ) m) δ', f_n ∝ δ^{3/2}, k = df_n/dδ = (3/2) f_n/δ. In units where
// f_n(δ*) = m δ*/τ² and δ*/τ is the impact speed, x'' = −x^{3/2} − 2ζ√(3/2) x^{1/4} x', x'(0) = 1:
// the coefficient of restitution depends on ζ alone, not on the impact speed. To first order the
// energy lost is ∫ c δ'² dt over the undamped collision,
//   ΔE/E = 2 · 2ζ√(3/2) · 2 ∫₀^{x_max} x^{1/4} √(1 − (4/5) x^{5/2}) dx = (8π/5) √(15/8) ζ
// (the integral is (2/5)√(5/4) B(1/2, 3/2) = (π/5)√(5/4)), so 1 − e = (4π/5) √(15/8) ζ + O(ζ²).
// An independent solve of the dimensionless equation (RK4) gives (1 − e)/(that) = 0.9976 at
// ζ = 1e-3 and 0.976 at ζ = 1e-2: the O(ζ²) term is ~2.4 ζ relative.
double first_order_loss(double zeta) { return 0.8 * M_PI * std::sqrt(15.0 / 8.0) * zeta; }

constexpr double kR = 0.1e-3;  // [m]

/// Steps until the two grains have touched (gap < 0) and are apart again: then no force acts and
/// the velocities are final.
template <class Step, class Gap>
void collide(Step step, Gap gap) {
  bool touched = false;
  for (long s = 0; s < 20000000; ++s) {
    step();
    const double d = gap();
    if (d < 0) touched = true;
    if (touched && d > 1e-6 * kR) break;
  }
  EXPECT_TRUE(touched);
}

/// Two equal grains approaching head-on along x at relative speed v [m/s], one box far from any
/// other; returns the restitution coefficient −v_after / v_before of the normal relative velocity.
double restitution_engine(double zeta, double v) {
  Grains g;
  g.add(1.0e-3, 1.0e-3, kR, 2500.0);
  g.add(1.0e-3 + 2 * kR * (1 + 1e-5), 1.0e-3, kR, 2500.0);  // 2 nm apart
  g.vx[0] = 0.5 * v;
  g.vx[1] = -0.5 * v;
  Box box;
  box.lx = box.ly = 4e-3;
  box.periodic_y = true;
  EngineOptions o;
  o.friction = false;
  o.normal_dashpot = zeta;
  // dt from the Hertz stiffness at the largest overlap, (5/4)^{2/5} δ*: a fine step, so the
  // integration error is far below the tolerances.
  o.dt = 2e-10;
  Engine e(g, box, test::glass(), o);
  collide([&] { e.step(); }, [&] { return e.grains().x[1] - e.grains().x[0] - 2 * kR; });
  return (e.grains().vx[1] - e.grains().vx[0]) / v;
}

double restitution_response(double zeta, double v) {
  // Reference at rest and just touching (no force); the collision is all response.
  Grains g;
  g.add(1.0e-3, 1.0e-3, kR, 2500.0);
  g.add(1.0e-3 + 2 * kR, 1.0e-3, kR, 2500.0);
  Box box;
  box.lx = box.ly = 4e-3;
  box.periodic_y = true;
  EngineOptions o;
  o.friction = false;
  o.normal_dashpot = zeta;
  o.dt = 2e-10;
  ResponseEngine e(g, box, test::glass(), o);
  e.vx[0] = 0.5 * v;
  e.vx[1] = -0.5 * v;
  e.compute_forces();
  collide([&] { e.step(); }, [&] { return e.ux[1] - e.ux[0]; });
  return (e.vx[1] - e.vx[0]) / v;
}

TEST(NormalDashpot, RestitutionMatchesTheFirstOrderAnalyticLoss) {
  const double zeta = 1e-3;
  const double expected = first_order_loss(zeta);
  // 1 % of the loss: the O(ζ²) term is 0.24 % here, the Verlet error far less.
  const double e_engine = restitution_engine(zeta, 0.02), e_response = restitution_response(zeta, 0.02);
  EXPECT_NEAR(1.0 - e_engine, expected, 0.01 * expected);
  EXPECT_NEAR(1.0 - e_response, expected, 0.01 * expected);
  RecordProperty("loss_engine_over_first_order", test::sci((1.0 - e_engine) / expected));
  RecordProperty("loss_response_over_first_order", test::sci((1.0 - e_response) / expected));
}

TEST(NormalDashpot, RestitutionDoesNotDependOnTheImpactSpeed) {
  // Strong damping, far from the first-order regime: e depends on ζ alone (see above).
  const double zeta = 0.1;
  const double e1 = restitution_engine(zeta, 0.005), e2 = restitution_engine(zeta, 0.05);
  EXPECT_NEAR(e1, e2, 2e-3);
  const double r1 = restitution_response(zeta, 0.005), r2 = restitution_response(zeta, 0.05);
  EXPECT_NEAR(r1, r2, 2e-3);
  EXPECT_NEAR(r1, e1, 2e-3);  // the two engines model the same contact
  RecordProperty("e_engine", test::sci(e1));
  RecordProperty("e_response", test::sci(r1));
  EXPECT_LT(e1, 0.8);         // and the dashpot really acts (RK4: e = 0.725 at ζ = 0.1)
  EXPECT_GT(e1, 0.65);
}

TEST(NormalDashpot, WithoutDashpotTheCollisionIsElastic) {
  EXPECT_NEAR(restitution_engine(0.0, 0.02), 1.0, 1e-6);
  EXPECT_NEAR(restitution_response(0.0, 0.02), 1.0, 1e-6);
}

// The key run.normal_dashpot through the run stage into a packing's response.
const auto* const kScratch = test::remove_scratch_at_exit("dashpot");

/// Kinetic energy at the end of a run over its maximum, with global damping off.
double final_kinetic_fraction(double dashpot) {
  const auto dir = test::fresh_dir("dashpot", "dashpot_" + std::to_string(dashpot)).string();
  const Scene scene = granwave::parse_scene("name = \"dashpot\"\nseed = 3\n[packing]\nn_grains = 200\n"
                                  "[probes]\npositions = \"0,-1\"\n[run]\ndamping = 0.0\ndamping_rot = 0.0\nmax_time = 2e-5\nforce_amplitude = 1e-4\n",
                                  "test", {"run.normal_dashpot=" + std::to_string(dashpot)});
  granwave::stage_prepare(scene, dir, true);
  granwave::stage_run(scene, dir + "/packing.h5", dir, true);
  const auto f = h5::File::open(dir + "/run.h5");
  const std::vector<double> ke = f.read_doubles("/probes/kinetic_energy");
  EXPECT_GT(ke.size(), 10u);
  return ke.back() / *std::max_element(ke.begin(), ke.end());
}

// Reference: without global damping the response conserves energy, so its kinetic energy keeps
// oscillating at a fair fraction of its maximum; a contact dashpot at 0.3 of critical damps a mode
// of frequency ω at ~0.3 ω²/ω_c (ω_c ~ 1e7 rad/s the contact frequency), so even the box's slow
// modes (ω ~ 1e6 rad/s) lose a factor well beyond 20 in energy over the 20 µs run. Before, the key
// was validated but reached no engine, and both runs were the same.
TEST(NormalDashpot, DissipatesTheResponseOfAPacking) {
  const double without = final_kinetic_fraction(0.0), with = final_kinetic_fraction(0.3);
  EXPECT_GT(without, 0.05);
  EXPECT_LT(with, 0.05 * without);
}

}  // namespace
}  // namespace granwave
