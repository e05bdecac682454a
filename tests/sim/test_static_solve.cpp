// The static response (sim/static_solve.h loaded by ResponseEngine::set_linear_response): forces
// consistent to first order next to rattlers, an answer that does not depend on f, and a solve
// that needs no regularisation.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "probes/coarse_grain.h"
#include "probes/response_stress.h"
#include "sim/prepare.h"
#include "sim/response.h"
#include "core/errors.h"
#include "sim/random.h"
#include "sim/static_solve.h"
#include "sim/stiffness.h"
#include "sim_test_util.h"

namespace granwave {
namespace {

/// A prepared 400-grain packing with walls in which every rattler is moved next to a backbone
/// neighbour, alternately to an overlap of ~1e-19 m (about one ulp of its position; a near-zero
/// contact) and to a gap of that size on the side that neighbour moves towards under the load (a
/// gap the linear displacement closes in the nonlinear law). The packing stays in equilibrium:
/// those contacts carry ~1e-19 <f>, and the rattlers stay rattlers.
struct RattlerPacking {
  Packing pk;
  int centre = -1;
  int touching = 0, gaps = 0;
};

/// Built from the first seed (from 7) whose packing offers both kinds of moved rattler: which
/// rattlers can be moved depends on the realisation, not on the physics tested.
RattlerPacking make_rattler_packing(unsigned seed) {
  {
    test::SingleThread one;
    RattlerPacking out;
    out.pk = test::small_packing(400, seed, true);
    Grains& g = out.pk.grains;
    const Box& box = out.pk.box;
    out.centre = test::central_grain(out.pk);
    // Where the backbone goes under a downward force on the centre (rattlers do not take part).
    const StaticSolution u0 = solve_static_response(g, box, test::glass(), false,
                                                    {out.centre, 0.0, -1e-4 * out.pk.stats.mean_force}, out.pk.rattler);
    for (std::size_t r = 0; r < g.size(); ++r) {
      if (g.is_wall[r] || !out.pk.rattler[r]) continue;
      const bool touch = out.touching <= out.gaps;
      // Touching: the nearest backbone neighbour by surface gap. Gap: among the backbone grains
      // within one radius, the one moving fastest towards the rattler.
      int best = -1;
      double best_score = -1e300;
      for (std::size_t b = 0; b < g.size(); ++b) {
        if (b == r || out.pk.rattler[b]) continue;
        const double dx = box.dx(g.x[b], g.x[r]), dy = box.dy(g.y[b], g.y[r]);
        const double d = std::hypot(dx, dy), gap = d - g.radius[r] - g.radius[b];
        if (gap > g.radius[r]) continue;
        const double score = touch ? -gap : (u0.ux[b] * dx + u0.uy[b] * dy) / d;
        if (score > best_score) {
          best_score = score;
          best = static_cast<int>(b);
        }
      }
      if (best < 0 || (!touch && best_score <= 0.0)) continue;
      const double dx = box.dx(g.x[best], g.x[r]), dy = box.dy(g.y[best], g.y[r]);
      const double d = std::hypot(dx, dy);
      const double sep = (g.radius[r] + g.radius[best]) * (touch ? 1.0 - 4e-16 : 1.0 + 4e-16);
      const double nx = g.x[best] + dx / d * sep, ny = g.y[best] + dy / d * sep;
      // Keep the move only if the rattler then overlaps nothing else.
      bool clear = true;
      for (std::size_t c = 0; c < g.size() && clear; ++c) {
        if (c == r || static_cast<int>(c) == best) continue;
        clear = std::hypot(box.dx(nx, g.x[c]), box.dy(ny, g.y[c])) > g.radius[r] + g.radius[c];
      }
      if (!clear) continue;
      g.x[r] = box.wrap_x(nx);
      g.y[r] = ny;
      (touch ? out.touching : out.gaps)++;
    }
    out.pk.stats = measure_packing(g, box, test::glass(), 2, &out.pk.rattler);
    return out;
  }
}

const RattlerPacking& rattler_packing() {
  static const RattlerPacking rp = [] {
    for (unsigned seed = 7; seed < 17; ++seed) {
      RattlerPacking out = make_rattler_packing(seed);
      if (out.touching > 0 && out.gaps > 0) return out;
    }
    return make_rattler_packing(7);  // the test's own assertions then say what is missing
  }();
  return rp;
}

ResponseEngine linear_engine(const Packing& pk, int grain, double fy, bool friction) {
  Material m = test::glass();
  m.friction = friction ? 0.3 : 0.0;
  EngineOptions o;
  o.friction = friction;
  const PointForce f{grain, 0.0, fy};
  const StaticSolution s = solve_static_response(pk.grains, pk.box, m, friction, f, pk.rattler);
  ResponseEngine e(pk.grains, pk.box, m, o);
  e.set_point_force(f);
  e.set_linear_response(s);
  return e;
}

/// σ_yy of the whole field per unit force [1/m], on cells l = 0.5 mm centred on the force.
std::vector<double> field_per_unit_force(const ResponseEngine& e, int grain, double f) {
  const Grains& g = e.reference();
  auto grid = probes::make_periodic_grid(g.x[grain], g.y[grain], 0.5e-3, e.box().lx, 0.0, e.box().ly);
  probes::ResponseStress rs(grid, {}, e);
  std::vector<double> yy = rs.field(e).yy;
  for (double& v : yy) v /= f;
  return yy;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Reference: Newton's third law and the linear system itself. The forces of the loaded state are
// the linear force changes of the network's contacts, so the net force on every mobile grain is
// (K u − f) on that grain: round-off, ~1e-16·cond(K)·f, far below 1e-10 f. Before, the stress was
// evaluated with the nonlinear law at the linear u, so the ~1e-19 m gaps next to rattlers closed
// onto grains held at u = 0 and carried ~1e-3 f unbalanced.
TEST(StaticSolve, ForcesBalanceToRoundOffNextToRattlers) {
  test::SingleThread one;
  const RattlerPacking& rp = rattler_packing();
  ASSERT_GT(rp.touching, 0);
  ASSERT_GT(rp.gaps, 0);
  for (bool friction : {false, true}) {
    const double f = 1e-4 * rp.pk.stats.mean_force;
    ResponseEngine e = linear_engine(rp.pk, rp.centre, -f, friction);
    // The case is really there: at this f the full law would close gaps onto rattlers.
    EXPECT_GT(e.linear_validity().closed, 0) << "friction " << friction;
    EXPECT_LE(e.max_residual_force(), 1e-10 * f) << "friction " << friction;
    double bfx, bfy, tfx, tfy;
    e.wall_forces(bfx, bfy, tfx, tfy);
    EXPECT_NEAR(bfy + tfy, -f, 1e-10 * f);
    EXPECT_NEAR(bfx + tfx, 0.0, 1e-10 * f);
  }
}

// Reference: linearity. The static response is the solution of a linear system, so the stress per
// unit force is the same for every f, here from 1e-8 to 1e-3 <f>, to 1e-6 of its peak (the
// coarse-graining's convective term, computed by difference of clipped segment lengths, keeps
// ~1e-9 relative at the smallest f). Before, the error grew like √f.
TEST(StaticSolve, ResponsePerUnitForceIsIndependentOfTheForce) {
  test::SingleThread one;
  const RattlerPacking& rp = rattler_packing();
  for (bool friction : {false, true}) {
    const double fbar = rp.pk.stats.mean_force;
    ResponseEngine e0 = linear_engine(rp.pk, rp.centre, -1e-6 * fbar, friction);
    const std::vector<double> ref = field_per_unit_force(e0, rp.centre, 1e-6 * fbar);
    const double peak = max_abs(ref);
    ASSERT_GT(peak, 0.0);
    for (double amp : {1e-8, 1e-7, 1e-5, 1e-4, 1e-3}) {
      ResponseEngine e = linear_engine(rp.pk, rp.centre, -amp * fbar, friction);
      const std::vector<double> v = field_per_unit_force(e, rp.centre, amp * fbar);
      double diff = 0.0;
      for (std::size_t k = 0; k < v.size(); ++k) diff = std::max(diff, std::abs(v[k] - ref[k]));
      EXPECT_LE(diff, 1e-6 * peak) << "f = " << amp << " <f>, friction " << friction;
    }
  }
}

// Reference: the answer of a linear solve does not depend on how the matrix is regularised. With
// per-unknown scaling and no shift, the solution satisfies the unshifted K u = f to round-off, in
// the rotation rows too (the old shift 1e-12·mean(diag K), set by the translations [N/m], was
// 7e-5 of the rotational stiffness [N·m], and the refinement converged to the shifted system).
// The residual is computed here from the assembled K, not taken from the solver.
TEST(StaticSolve, SolvesTheUnshiftedSystemToRoundOff) {
  test::SingleThread one;
  const RattlerPacking& rp = rattler_packing();
  const double f = 1e-6 * rp.pk.stats.mean_force;
  Material m = test::glass();
  for (bool friction : {false, true}) {
    m.friction = friction ? 0.3 : 0.0;
    const StaticSolution s = solve_static_response(rp.pk.grains, rp.pk.box, m, friction, {rp.centre, 0.0, -f}, rp.pk.rattler);
    Grains g = rp.pk.grains;
    EngineOptions o;
    o.friction = friction;
    o.dt = 1.0;
    Engine e(g, rp.pk.box, m, o);
    const DofMap map = make_dof_map(e.grains(), friction, &s.dropped);
    const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), e.grains(), e.law(), map, friction);
    const int k = map.per_grain;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(map.size()), load = Eigen::VectorXd::Zero(map.size());
    for (std::size_t a = 0; a < g.size(); ++a) {
      const int d = map.dof[a];
      if (d < 0) {
        ASSERT_EQ(s.ux[a], 0.0);  // walls and dropped grains stay in place
        continue;
      }
      u[k * d] = s.ux[a];
      u[k * d + 1] = s.uy[a];
      if (k == 3) u[k * d + 2] = s.theta[a];
    }
    load[k * map.dof[rp.centre] + 1] = -f;
    EXPECT_LE((K * u - load).norm() / f, 1e-12) << "friction " << friction;
    EXPECT_LT(s.uy[rp.centre], 0.0);
  }
}

// A force on a rattler cannot be transmitted: a clear input error, not a run that never settles.
TEST(StaticSolve, RefusesAForceOnARattler) {
  const RattlerPacking& rp = rattler_packing();
  int rattler = -1;
  for (std::size_t a = 0; a < rp.pk.grains.size() && rattler < 0; ++a)
    if (rp.pk.rattler[a] && !rp.pk.grains.is_wall[a]) rattler = static_cast<int>(a);
  ASSERT_GE(rattler, 0);
  EXPECT_THROW(solve_static_response(rp.pk.grains, rp.pk.box, test::glass(), true, {rattler, 0.0, -1e-7}, rp.pk.rattler),
               InputError);
}


// Large systems are factorised by CHOLMOD's supernodal LLᵀ, small ones by Eigen's simplicial
// LDLᵀ: both solve the same K u = f, so with each refined to a relative residual ≤ 1e-12 the
// displacements differ by round-off amplified by the conditioning, ~cond(K)·1e-12 of max |u|.
// 1e-9 allows an effective cond(K) of 1e3 (measured: 3e-11); a wrong system (another ordering
// of the unknowns, a lost row) would be off by O(1).
TEST(StaticSolve, SupernodalAndSimplicialFactorisationsAgree) {
  const RattlerPacking& rp = rattler_packing();
  for (bool friction : {false, true}) {
    const PointForce f{rp.centre, 0.0, -1e-4 * rp.pk.stats.mean_force};
    const StaticSolution simplicial =
        solve_static_response(rp.pk.grains, rp.pk.box, test::glass(), friction, f, rp.pk.rattler, 1L << 40);
    const StaticSolution supernodal =
        solve_static_response(rp.pk.grains, rp.pk.box, test::glass(), friction, f, rp.pk.rattler, 0);
    EXPECT_STREQ(simplicial.solver, "Eigen simplicial LDLT");
#ifdef GRANWAVE_HAVE_CHOLMOD
    EXPECT_STREQ(supernodal.solver, "CHOLMOD supernodal LLT");
#endif
    EXPECT_LE(simplicial.residual, 1e-12);
    EXPECT_LE(supernodal.residual, 1e-12);
    double umax = 0.0, diff = 0.0;
    for (std::size_t a = 0; a < simplicial.ux.size(); ++a) {
      umax = std::max(umax, std::hypot(simplicial.ux[a], simplicial.uy[a]));
      diff = std::max(diff, std::hypot(simplicial.ux[a] - supernodal.ux[a], simplicial.uy[a] - supernodal.uy[a]));
    }
    ASSERT_GT(umax, 0.0);
    EXPECT_LE(diff, 1e-9 * umax) << "friction " << friction;
  }
}

/// The test packing with its grains in a random index order: the spatial order a preparation
/// leaves is near-banded, so numbering by index would hide an ordering that does nothing.
Packing shuffled(const Packing& pk, std::uint64_t seed) {
  Packing out = pk;
  std::vector<std::size_t> order(pk.grains.size());
  for (std::size_t a = 0; a < order.size(); ++a) order[a] = a;
  Random rng(seed);
  for (std::size_t a = order.size(); a > 1; --a) std::swap(order[a - 1], order[rng.below(a)]);
  out.grains.permute(order);
  for (std::size_t a = 0; a < order.size(); ++a) out.rattler[a] = pk.rattler[order[a]];
  return out;
}

// Reference: a renumbering of the unknowns is a permutation P, and the assembly in the new
// numbering must be P K Pᵀ entry for entry, the same bits (the same sums in the same order), with
// every column's rows strictly ascending (compressed, sorted: what Eigen and CHOLMOD read).
TEST(StaticSolve, OrderedAssemblyIsThePermutedMatrix) {
  test::SingleThread one;
  const RattlerPacking& rp = rattler_packing();
  for (bool friction : {false, true}) {
    Grains g = rp.pk.grains;
    EngineOptions o;
    o.friction = friction;
    o.dt = 1.0;
    Engine e(g, rp.pk.box, test::glass(), o);
    const DofMap natural = make_dof_map(e.grains(), friction, &rp.pk.rattler);
    const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), e.grains(), e.law(), natural, friction);
    for (GrainOrdering how : {GrainOrdering::amd, GrainOrdering::metis}) {
      const std::vector<int> order = grain_order(e.network(), natural, how);
      const DofMap map = make_dof_map(e.grains(), friction, &rp.pk.rattler, &order);
      ASSERT_EQ(map.count, natural.count);
      int moved = 0;
      for (std::size_t a = 0; a < g.size(); ++a) moved += map.dof[a] != natural.dof[a];
      EXPECT_GT(moved, natural.count / 2) << "the ordering must renumber, or this test shows nothing";
      const Eigen::SparseMatrix<double> Kp = assemble_stiffness(e.network(), e.grains(), e.law(), map, friction);
      const int k = map.per_grain;
      std::vector<int> back(map.count);  // new grain number -> old grain number
      for (std::size_t a = 0; a < g.size(); ++a)
        if (map.dof[a] >= 0) back[map.dof[a]] = natural.dof[a];
      long checked = 0;
      for (int c = 0; c < Kp.outerSize(); ++c) {
        int last = -1;
        for (Eigen::SparseMatrix<double>::InnerIterator it(Kp, c); it; ++it) {
          ASSERT_GT(it.row(), last) << "column " << c << " not sorted";
          last = static_cast<int>(it.row());
          const double old = K.coeff(k * back[it.row() / k] + it.row() % k, k * back[c / k] + c % k);
          EXPECT_EQ(it.value(), old) << "entry (" << it.row() << ", " << c << ")";
          checked += it.value() != 0.0;
        }
      }
      // Every non-zero of K is there: the same count of non-zeros on both sides.
      long nonzero = 0;
      for (int c = 0; c < K.outerSize(); ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) nonzero += it.value() != 0.0;
      EXPECT_EQ(checked, nonzero);
    }
  }
}

// Reference: sparse elimination on a planar graph. In a random numbering the factor of the
// contact network's K fills in most of its profile (O(n^1.5) and more), a fill-reducing order
// keeps it near O(n log n): at 400 grains the orderings must at least halve nnz(L) of the shuffled
// packing's index order (measured: by 3 to 5 times).
TEST(StaticSolve, GrainOrderingsReduceTheFill) {
  test::SingleThread one;
  const Packing pk = shuffled(rattler_packing().pk, 5);
  Grains g = pk.grains;
  EngineOptions o;
  o.friction = true;
  o.dt = 1.0;
  Engine e(g, pk.box, test::glass(), o);
  const DofMap natural = make_dof_map(e.grains(), true, &pk.rattler);
  auto factor_nonzeros = [&](GrainOrdering how) {
    const std::vector<int> order = grain_order(e.network(), natural, how);
    const DofMap map = make_dof_map(e.grains(), true, &pk.rattler, &order);
    const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), e.grains(), e.law(), map, true);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt;
    ldlt.analyzePattern(K);
    ldlt.factorize(K);
    EXPECT_EQ(ldlt.info(), Eigen::Success);
    return static_cast<double>(ldlt.matrixL().nestedExpression().nonZeros());
  };
  const double index = factor_nonzeros(GrainOrdering::index);
  for (GrainOrdering how : {GrainOrdering::amd, GrainOrdering::metis}) {
    const double ordered = factor_nonzeros(how);
    EXPECT_LT(ordered, 0.5 * index) << "ordering " << static_cast<int>(how);
    RecordProperty("fill_ratio_" + std::to_string(static_cast<int>(how)), test::sci(index / ordered));
  }
}

// Reference: a renumbering does not change the solution of K u = f; each ordering's solve, refined
// to a relative residual ≤ 1e-12, gives the same displacements to round-off amplified by the
// conditioning (the tolerance of SupernodalAndSimplicialFactorisationsAgree), on the shuffled
// packing (grain indices then say nothing of the geometry) and for both factorisations.
TEST(StaticSolve, OrderingsGiveTheSameDisplacements) {
  const Packing pk = shuffled(rattler_packing().pk, 5);
  int centre = test::central_grain(pk);
  for (bool friction : {false, true}) {
    const PointForce f{centre, 0.0, -1e-4 * pk.stats.mean_force};
    const StaticSolution ref =
        solve_static_response(pk.grains, pk.box, test::glass(), friction, f, pk.rattler, 1L << 40, GrainOrdering::index);
    double umax = 0.0;
    for (std::size_t a = 0; a < ref.ux.size(); ++a) umax = std::max(umax, std::hypot(ref.ux[a], ref.uy[a]));
    ASSERT_GT(umax, 0.0);
    for (long supernodal_from : {1L << 40, 0L})
      for (GrainOrdering how : {GrainOrdering::amd, GrainOrdering::metis}) {
        const StaticSolution s =
            solve_static_response(pk.grains, pk.box, test::glass(), friction, f, pk.rattler, supernodal_from, how);
        EXPECT_LE(s.residual, 1e-12);
        double diff = 0.0;
        for (std::size_t a = 0; a < s.ux.size(); ++a)
          diff = std::max(diff, std::hypot(s.ux[a] - ref.ux[a], s.uy[a] - ref.uy[a]));
        EXPECT_LE(diff, 1e-9 * umax) << "friction " << friction << ", ordering " << static_cast<int>(how)
                                     << ", supernodal from " << supernodal_from;
      }
  }
}
}  // namespace
}  // namespace granwave
