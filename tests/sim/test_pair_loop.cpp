// The one pair loop (sim/pair_loop.h) and its evaluators (sim/contacts.h), instantiation against
// instantiation at finite displacement: the response engine's nonlinear forces against the
// engine's difference of two force evaluations, the linear evaluator against the nonlinear one
// (a finite difference, error ∝ |u|²), the stiffness matrix against the linear evaluator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/engine.h"
#include "sim/random.h"
#include "sim/response.h"
#include "sim/static_solve.h"
#include "sim/stiffness.h"
#include "tests/sim/sim_test_util.h"

using namespace granwave;

namespace {

const Packing& packing() { return test::small_packing(120); }

/// Smallest positive half overlap of the reference contacts [m]: displacements are scaled to it,
/// so no contact opens, closes or slides at the amplitudes used.
double min_overlap(const Packing& pk) {
  Grains g = pk.grains;
  EngineOptions o;
  o.friction = false;
  Engine e(g, pk.box, test::glass(), o);
  double w = std::numeric_limits<double>::max();
  for (std::size_t p = 0; p < e.neighbors().size(); ++p)
    if (e.network().fn[p] > 0.0) w = std::min(w, e.network().w[p]);
  return w;
}

/// Random displacement of magnitude up to `amp` [m] on every mobile grain.
void random_displacement(const Grains& g, double amp, std::uint64_t seed, std::vector<double>& ux,
                         std::vector<double>& uy) {
  Random rng(seed);
  ux.assign(g.size(), 0.0);
  uy.assign(g.size(), 0.0);
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    ux[a] = amp * test::symmetric(rng);
    uy[a] = amp * test::symmetric(rng);
  }
}

}  // namespace

// Reference: the response engine evaluates F(x_ref + u) − F(x_ref) without subtracting two large
// numbers; the engine evaluates both terms and subtracts. The engine's positions x_ref + u are
// rounded to ε|x| (|x| up to the box size, ~10⁴ overlaps), and so are its branch vectors and
// ½(R_a + R_b − r): a contact force is off by up to ~ε(|x_a| + |x_b| + |y_a| + |y_b|)·k, k its
// stiffness k_n + f_n/r. So the two agree to 8 ε Σ_contacts k (|x_a| + |x_b| + |y_a| + |y_b|) per
// grain, and no better: that is the cancellation round-off. The displacement is 1e-2 of the
// weakest contact's overlap, so a linearised or otherwise wrong increment would be off by ~1e-2
// of the change, far above the bound (checked: the change is > 1e3 × the bound). Springs are not
// advanced (compute_forces), so this holds the normal and geometric parts with friction on.
TEST(PairLoop, ResponseForcesEqualTheEngineDifference) {
  test::SingleThread one;
  const Packing& pk = packing();
  const double w = min_overlap(pk);
  std::vector<double> ux, uy;
  random_displacement(pk.grains, 1e-2 * w, 11, ux, uy);
  EngineOptions o;
  o.friction = true;
  o.dt = 1e-9;
  Grains at_ref = pk.grains, moved = pk.grains;
  for (std::size_t a = 0; a < moved.size(); ++a) {
    moved.x[a] = pk.box.wrap_x(moved.x[a] + ux[a]);
    moved.y[a] += uy[a];
  }
  Engine e0(at_ref, pk.box, test::glass(), o), e1(moved, pk.box, test::glass(), o);
  ResponseEngine r(pk.grains, pk.box, test::glass(), o);
  r.ux = ux;
  r.uy = uy;
  r.compute_forces();
  // Cancellation bound per grain from the contacts of e1 (the same pairs as e0's: the list is
  // built with a skin far above the displacement).
  ASSERT_EQ(e0.neighbors().i, e1.neighbors().i);
  const auto& nl = e1.neighbors();
  const auto& pf = e1.network();
  std::vector<double> bound(moved.size(), 0.0);
  const double eps = std::numeric_limits<double>::epsilon();
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (pf.fn[p] <= 0.0) continue;
    const int a = nl.i[p], b = nl.j[p];
    const double reff = effective_radius(moved.radius[a], moved.radius[b]);
    const double k = e1.law().normal_stiffness_r(pf.w[p], reff) + pf.fn[p] / pf.r[p];
    const double b_p =
        8.0 * eps * k * (std::abs(moved.x[a]) + std::abs(moved.x[b]) + std::abs(moved.y[a]) + std::abs(moved.y[b]));
    bound[a] += b_p;
    bound[b] += b_p;
  }
  double worst = 0.0, smallest_ratio = std::numeric_limits<double>::max();
  for (std::size_t a = 0; a < moved.size(); ++a) {
    if (moved.is_wall[a] || bound[a] == 0.0) continue;
    const double dx = moved.fx[a] - at_ref.fx[a], dy = moved.fy[a] - at_ref.fy[a];
    const double err = std::hypot(r.fx[a] - dx, r.fy[a] - dy);
    EXPECT_LE(err, bound[a]) << "grain " << a;
    worst = std::max(worst, err / bound[a]);
    smallest_ratio = std::min(smallest_ratio, std::hypot(dx, dy) / bound[a]);
  }
  EXPECT_GT(smallest_ratio, 1e3);  // the change is far above round-off: the check has teeth
  RecordProperty("worst_err_over_bound", test::sci(worst));
  RecordProperty("smallest_change_over_bound", test::sci(smallest_ratio));
}

namespace {

/// Largest difference between the nonlinear response one step after rest with velocities v, ω
/// (so u = dt v, θ = dt ω, and the springs hold the slip over that step) and the linear response
/// at the same (u, θ), over the mobile grains, forces and torques/R [N].
double nonlinear_minus_linear(const Packing& pk, double amp, double& scale) {
  const double w = min_overlap(pk);
  EngineOptions o;
  o.friction = true;
  o.dt = 1e-9;  // [s] u = dt v
  ResponseEngine nl(pk.grains, pk.box, test::glass(), o);
  std::vector<double> vx, vy;
  random_displacement(pk.grains, amp * w / o.dt, 5, vx, vy);
  nl.vx = vx;
  nl.vy = vy;
  Random rng(9);
  for (std::size_t a = 0; a < pk.grains.size(); ++a)
    if (!pk.grains.is_wall[a]) nl.omega[a] = amp * w / o.dt / pk.grains.radius[a] * test::symmetric(rng);
  nl.step();
  StaticSolution s;
  s.ux = nl.ux;
  s.uy = nl.uy;
  s.theta = nl.theta;
  s.dropped.assign(pk.grains.size(), 0);
  ResponseEngine lin(pk.grains, pk.box, test::glass(), o);
  lin.set_linear_response(s);
  double d = 0.0;
  scale = 0.0;
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    if (pk.grains.is_wall[a]) continue;
    const double R = pk.grains.radius[a];
    d = std::max({d, std::abs(nl.fx[a] - lin.fx[a]), std::abs(nl.fy[a] - lin.fy[a]),
                  std::abs(nl.torque[a] - lin.torque[a]) / R});
    scale = std::max({scale, std::abs(lin.fx[a]), std::abs(lin.fy[a])});
  }
  return d;
}

}  // namespace

// Reference: the linear evaluator is the derivative of the nonlinear one (normal, turning normal,
// Mindlin spring with rotations), so their difference at (u, θ) is second order: halving the
// amplitude divides it by 4 (3.5 … 4.5 allows for the third-order term at u = 1e-3 w_min); a
// first-order mistake in either would give 2. At the smaller amplitude the difference is a small
// fraction of the response itself.
TEST(PairLoop, LinearEvaluatorIsTheDerivativeOfTheNonlinearOne) {
  test::SingleThread one;
  const Packing& pk = packing();
  double s1, s2;
  const double d1 = nonlinear_minus_linear(pk, 2e-3, s1);
  const double d2 = nonlinear_minus_linear(pk, 1e-3, s2);
  ASSERT_GT(d2, 0.0);
  EXPECT_GT(d1 / d2, 3.5);
  EXPECT_LT(d1 / d2, 4.5);
  EXPECT_LT(d2, 1e-2 * s2);
  RecordProperty("ratio", test::sci(d1 / d2));
  RecordProperty("relative_difference", test::sci(d2 / s2));
}

// Reference: assemble_stiffness and the linear evaluator come from the same LinearContact, so
// −K u equals the linear forces on every unknown (x, y, θ) to round-off (1e-12 of the largest).
TEST(PairLoop, StiffnessTimesDisplacementIsTheLinearForce) {
  test::SingleThread one;
  const Packing& pk = packing();
  EngineOptions o;
  o.friction = true;
  o.dt = 1e-9;
  Grains g = pk.grains;
  Engine e(g, pk.box, test::glass(), o);
  const DofMap map = make_dof_map(e.grains(), true);
  const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), e.grains(), e.law(), map, true);
  const double w = min_overlap(pk);
  StaticSolution s;
  random_displacement(pk.grains, 1e-3 * w, 3, s.ux, s.uy);
  s.theta.assign(g.size(), 0.0);
  Random rng(4);
  for (std::size_t a = 0; a < g.size(); ++a)
    if (!g.is_wall[a]) s.theta[a] = 1e-3 * w / g.radius[a] * test::symmetric(rng);
  s.dropped.assign(g.size(), 0);
  Eigen::VectorXd u(map.size());
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (map.dof[a] < 0) continue;
    u[3 * map.dof[a]] = s.ux[a];
    u[3 * map.dof[a] + 1] = s.uy[a];
    u[3 * map.dof[a] + 2] = s.theta[a];
  }
  const Eigen::VectorXd ku = K * u;
  ResponseEngine lin(pk.grains, pk.box, test::glass(), o);
  lin.set_linear_response(s);
  const double big = ku.cwiseAbs().maxCoeff();
  ASSERT_GT(big, 0.0);
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (map.dof[a] < 0) continue;
    const int d = 3 * map.dof[a];
    EXPECT_NEAR(lin.fx[a], -ku[d], 1e-12 * big) << "grain " << a;
    EXPECT_NEAR(lin.fy[a], -ku[d + 1], 1e-12 * big) << "grain " << a;
    EXPECT_NEAR(lin.torque[a], -ku[d + 2], 1e-12 * big * g.radius[a]) << "grain " << a;
  }
}

// Behaviour: the pair loop's static share-out, its order-free tally and the force sums in a fixed
// order per grain make a run independent of the thread count, bit for bit (same scene and seed,
// same bits, for 1 and 2 threads), nonlinear counters included.
TEST(PairLoop, ResponseRunIsTheSameBitsOnOneAndTwoThreads) {
  const Packing& pk = packing();
  auto run = [&](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    EngineOptions o;
    o.friction = true;
    o.damping = o.damping_rot = 1e5;
    ResponseEngine e(pk.grains, pk.box, test::glass(), o);
    e.set_nonlinear_floor(0.0);  // counts every contact the linear law would be off at
    e.set_point_force({test::central_grain(pk), 0.0, -1e-2 * pk.stats.mean_force});
    for (int s = 0; s < 300; ++s) e.step();
    omp_set_num_threads(saved);
    return e;
  };
  const ResponseEngine one = run(1), two = run(2);
  EXPECT_EQ(one.ux, two.ux);
  EXPECT_EQ(one.uy, two.uy);
  EXPECT_EQ(one.omega, two.omega);
  EXPECT_EQ(one.fx, two.fx);
  EXPECT_EQ(one.tangential_force(), two.tangential_force());
  EXPECT_EQ(one.nonlinear_count().total(), two.nonlinear_count().total());
  EXPECT_EQ(one.nonlinear_count().max_excess, two.nonlinear_count().max_excess);
  double umax = 0.0;
  for (double u : one.uy) umax = std::max(umax, std::abs(u));
  EXPECT_GT(umax, 0.0);
}

// Behaviour: step(n) runs n steps in one team of threads (two barriers a step, a rebuild ending
// the team's run) and gives the same bits as n calls of step(), on two threads, through pair-list
// rebuilds (a force of 3 <f> moves grains by more than half the skin within the run).
TEST(PairLoop, ManyStepsInOneTeamAreTheSameBitsAsOneByOne) {
  const Packing& pk = packing();
  auto run = [&](bool together) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(2);
    EngineOptions o;
    o.friction = true;
    o.damping = o.damping_rot = 1e5;
    ResponseEngine e(pk.grains, pk.box, test::glass(), o);
    e.set_nonlinear_floor(0.0);
    e.set_point_force({test::central_grain(pk), 0.0, -3.0 * pk.stats.mean_force});
    if (together) {
      e.step(350);
      e.step(0);
      e.step(650);
    } else {
      for (int s = 0; s < 1000; ++s) e.step();
    }
    omp_set_num_threads(saved);
    return e;
  };
  const ResponseEngine one = run(false), many = run(true);
  // The pair list was rebuilt (at u ≠ 0) within the run, so the team stopped for it.
  const auto built = one.save_state().ux_built;
  ASSERT_TRUE(std::any_of(built.begin(), built.end(), [](double u) { return u != 0.0; }));
  EXPECT_EQ(built, many.save_state().ux_built);
  EXPECT_EQ(one.steps(), many.steps());
  EXPECT_EQ(one.time(), many.time());
  EXPECT_EQ(one.ux, many.ux);
  EXPECT_EQ(one.uy, many.uy);
  EXPECT_EQ(one.vx, many.vx);
  EXPECT_EQ(one.omega, many.omega);
  EXPECT_EQ(one.fx, many.fx);
  EXPECT_EQ(one.torque, many.torque);
  EXPECT_EQ(one.tangential_force(), many.tangential_force());
  EXPECT_EQ(one.nonlinear_count().total(), many.nonlinear_count().total());
  EXPECT_EQ(one.nonlinear_count().max_excess, many.nonlinear_count().max_excess);
}

// Behaviour: the stiffness assembly is the pair loop run serially into one triplet list, also when
// its caller is inside a parallel region (realisations side by side): each caller gets the whole
// matrix, not the share of the pairs its thread would get from an enclosing team.
TEST(PairLoop, StiffnessInsideAParallelRegionIsTheWholeMatrix) {
  const Packing& pk = packing();
  EngineOptions o;
  o.friction = true;
  o.dt = 1e-9;
  Grains g = pk.grains;
  Engine e(g, pk.box, test::glass(), o);
  const DofMap map = make_dof_map(e.grains(), true);
  const Eigen::SparseMatrix<double> serial = assemble_stiffness(e.network(), e.grains(), e.law(), map, true);
  int mismatches = 0;
#pragma omp parallel num_threads(2) reduction(+ : mismatches)
  {
    const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), e.grains(), e.law(), map, true);
    mismatches += K.nonZeros() != serial.nonZeros() || (Eigen::MatrixXd(K) - Eigen::MatrixXd(serial)).norm() != 0.0;
  }
  EXPECT_EQ(mismatches, 0);
}
