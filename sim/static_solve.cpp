#include "sim/static_solve.h"

#include <Eigen/SparseCholesky>
#ifdef GRANWAVE_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/lap.h"
#include "core/errors.h"
#include "sim/stiffness.h"

namespace granwave {

namespace {


/// Above this many unknowns CHOLMOD's supernodal LLᵀ (BLAS-3 on dense blocks of the factor) beats
/// Eigen's simplicial LDLᵀ; below, the simplicial one is faster. CPU time of factorisation + one
/// solve, one thread, AMD on the unknowns (bench/bench_static_solve.cpp): 19 k unknowns 45 vs
/// 59 ms, 29 k 110 vs 126 ms; 78 k 432 vs 370 ms, 117 k 2.4 vs 0.93 s (Eigen vs CHOLMOD). With
/// METIS on the grains (load 13): 19 k factorisation 25 vs 44 ms, 29 k 78 vs 69 ms (5 times fewer
/// instructions in the supernodal one, but its whole solve 146 vs 159 ms of process CPU).
constexpr Eigen::Index kSupernodalFrom = 60000;

/// Makes a solver keep the numbering K comes in (already fill-reducing, grain_order).
template <class Solver>
void keep_numbering(Solver&) {}  // Eigen's simplicial: NaturalOrdering in its type
#ifdef GRANWAVE_HAVE_CHOLMOD
template <class M, int UpLo>
void keep_numbering(Eigen::CholmodSupernodalLLT<M, UpLo>& solver) {
  solver.cholmod().nmethods = 1;
  solver.cholmod().method[0].ordering = CHOLMOD_NATURAL;
}
#endif

/// r = f − K u, and the componentwise backward error of u: max over rows of |r| / (|K| |u| + |f|)
/// (Oettli–Prager; the measure LAPACK's refinement stops on), 0 where a row is all zero.
double residual_of(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& f, const Eigen::VectorXd& u,
                   Eigen::VectorXd& r) {
  r = f;
  Eigen::VectorXd scale = f.cwiseAbs();
  for (int c = 0; c < K.outerSize(); ++c) {
    const double uc = u[c], au = std::abs(uc);
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
      r[it.row()] -= it.value() * uc;
      scale[it.row()] += std::abs(it.value()) * au;
    }
  }
  double berr = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    if (scale[i] > 0.0) berr = std::max(berr, std::abs(r[i]) / scale[i]);
  return berr;
}

/// x with K x = b, refined on the same factorisation while a step halves the componentwise
/// backward error and it is above the machine epsilon (there u solves a system within round-off
/// of K u = f, and the residual is the noise of its own evaluation: a step would cost a solve and
/// change nothing); false if the factorisation failed.
template <class Solver>
bool solve_refined(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& f, Eigen::VectorXd& u,
                   double& residual, int& refinements, StaticTiming& seconds) {
  Lap lap;
  Solver solver;
  keep_numbering(solver);
  solver.analyzePattern(K);
  seconds.order = lap();
  if (solver.info() != Eigen::Success) return false;
  solver.factorize(K);
  seconds.factor = lap();
  if (solver.info() != Eigen::Success) return false;
  u = solver.solve(f);
  Eigen::VectorXd res;
  double berr = residual_of(K, f, u, res);
  seconds.solve = lap();
  refinements = 0;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int it = 0; it < 4 && berr > eps; ++it) {
    const Eigen::VectorXd u2 = u + solver.solve(res);
    Eigen::VectorXd res2;
    const double now = residual_of(K, f, u2, res2);
    if (!(now < berr)) break;
    u = u2;
    res = std::move(res2);
    refinements = it + 1;
    const bool halved = now < 0.5 * berr;
    berr = now;
    if (!halved) break;
  }
  seconds.refine = lap();
  const double fn = f.norm();
  residual = fn > 0.0 ? res.norm() / fn : 0.0;
  return true;
}

}  // namespace

std::vector<int> grain_order(const ContactNetwork& net, const DofMap& map, GrainOrdering how) {
  const NeighborList& nl = net.pairs;
  const int n = map.count;
  std::vector<int> grain_of(n);
  for (std::size_t a = 0; a < map.dof.size(); ++a)
    if (map.dof[a] >= 0) grain_of[map.dof[a]] = static_cast<int>(a);
  if (how == GrainOrdering::automatic) how = GrainOrdering::amd;
  std::vector<int> perm(n);  // perm[new] = old, over the map's unknowns
  for (int d = 0; d < n; ++d) perm[d] = d;
  if (how != GrainOrdering::index && n > 0) {
    // The contact graph of the map's grains: the pattern of K with one entry per 2×2 (3×3) block.
    Eigen::SparseMatrix<double> G(n, n);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(n + 2 * nl.size());
    for (int d = 0; d < n; ++d) t.emplace_back(d, d, 1.0);
    for (std::size_t p = 0; p < nl.size(); ++p) {
      const int a = map.dof[nl.i[p]], b = map.dof[nl.j[p]];
      if (!net.touching(p) || a < 0 || b < 0) continue;
      t.emplace_back(a, b, 1.0);
      t.emplace_back(b, a, 1.0);
    }
    G.setFromTriplets(t.begin(), t.end());
    if (how == GrainOrdering::amd) {
      Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
      Eigen::AMDOrdering<int>()(G, pinv);
      for (int d = 0; d < n; ++d) perm[d] = pinv.indices()[d];
    } else {
#ifdef GRANWAVE_HAVE_CHOLMOD
      cholmod_common c;
      cholmod_start(&c);
      cholmod_sparse A = Eigen::viewAsCholmod(G);
      A.stype = 1;
      const bool ok = cholmod_metis(&A, nullptr, 0, 1, perm.data(), &c) != 0;
      cholmod_finish(&c);
      if (!ok) throw NumericalError("static solve: METIS could not order the contact graph");
#else
      throw InputError("static solve: METIS ordering needs granwave built with SuiteSparse (libsuitesparse-dev)");
#endif
    }
  }
  std::vector<int> order;
  order.reserve(map.dof.size());
  for (int d = 0; d < n; ++d) order.push_back(grain_of[perm[d]]);
  for (std::size_t a = 0; a < map.dof.size(); ++a)
    if (map.dof[a] < 0) order.push_back(static_cast<int>(a));
  return order;
}

StaticSolution solve_static_response(const Grains& reference, const Box& box, const Material& material,
                                     bool friction, const PointForce& force,
                                     const std::vector<std::uint8_t>& rattlers, long supernodal_from,
                                     GrainOrdering ordering) {
  Material m = material;
  if (!friction) m.friction = 0.0;
  const HertzMindlin law(m);
  return solve_static_response(contact_network(reference, box, law, default_skin(reference)), reference, law, friction,
                               force, rattlers, supernodal_from, ordering);
}

std::vector<std::uint8_t> out_of_network(const ContactNetwork& net, const Grains& g,
                                         const std::vector<std::uint8_t>& rattlers) {
  std::vector<std::uint8_t> dropped(g.size(), 1);
  for (std::size_t p = 0; p < net.size(); ++p)
    if (net.touching(p)) dropped[net.pairs.i[p]] = dropped[net.pairs.j[p]] = 0;
  for (std::size_t a = 0; a < rattlers.size() && a < g.size(); ++a)
    if (rattlers[a]) dropped[a] = 1;
  for (std::size_t a = 0; a < g.size(); ++a)
    if (g.is_wall[a]) dropped[a] = 0;
  return dropped;
}

StaticSolution solve_static_response(const ContactNetwork& net, const Grains& g, const HertzMindlin& law,
                                     bool friction, const PointForce& force,
                                     const std::vector<std::uint8_t>& rattlers, long supernodal_from,
                                     GrainOrdering ordering) {
  return solve_static_response(net, g, law, friction, ExternalLoad{{force.grain}, {force.fx}, {force.fy}}, rattlers,
                               supernodal_from, ordering);
}

StaticSolution solve_static_response(const ContactNetwork& net, const Grains& g, const HertzMindlin& law,
                                     bool friction, const ExternalLoad& load,
                                     const std::vector<std::uint8_t>& rattlers, long supernodal_from,
                                     GrainOrdering ordering) {
  Lap lap;
  StaticSolution out;
  // Rattlers and grains with no force-bearing contact carry nothing: they leave the network with
  // their (near-zero) contacts, and stay at u = 0.
  std::vector<std::uint8_t> dropped = out_of_network(net, g, rattlers);
  for (const int a : load.grain)
    if (a < 0 || a >= static_cast<int>(g.size()) || g.is_wall[a] || dropped[a])
      throw InputError(std::string(load.grain.size() == 1 ? "key 'run.force_grain'" : "key 'run.source_row'") +
                       ": grain " + std::to_string(a) +
                       " is a wall grain, a rattler or has no force-bearing contact: it cannot transmit the force");
  out.seconds.network = lap();
  const std::vector<int> order = grain_order(net, make_dof_map(g, friction, &dropped), ordering);
  const double order_s = lap();
  const DofMap map = make_dof_map(g, friction, &dropped, &order);
  const Eigen::SparseMatrix<double> K = assemble_stiffness(net, g, law, map, friction);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  const int k = map.per_grain;
  for (std::size_t i = 0; i < load.grain.size(); ++i) {
    f[k * map.dof[load.grain[i]]] += load.fx[i];
    f[k * map.dof[load.grain[i]] + 1] += load.fy[i];
  }
  out.seconds.assemble = lap();
  // No shift and no scaling, so nothing changes the answer: LDLᵀ needs only non-zero pivots (with
  // rattlers and their contacts out, K of the packings measured is even positive definite), and
  // it is not affected by the different units of the translation [N/m] and rotation [N·m] rows
  // (a symmetric diagonal scaling commutes with the factorisation). Eigen's simplicial LDLᵀ for
  // small systems, CHOLMOD's supernodal LLᵀ for large ones (when built with SuiteSparse), both in
  // the numbering K comes in (the grains' fill-reducing order); a K that is not positive definite
  // falls back to LDLᵀ.
  Eigen::VectorXd u;
  bool solved = false;
  using Matrix = Eigen::SparseMatrix<double>;
#ifndef GRANWAVE_HAVE_CHOLMOD
  (void)supernodal_from;
#else
  if (K.rows() >= (supernodal_from < 0 ? kSupernodalFrom : supernodal_from)) {
    solved = solve_refined<Eigen::CholmodSupernodalLLT<Matrix, Eigen::Upper>>(K, f, u, out.residual, out.refinements,
                                                                               out.seconds);
    out.solver = "CHOLMOD supernodal LLT";
  }
#endif
  if (!solved) {
    using Simplicial = Eigen::SimplicialLDLT<Matrix, Eigen::Upper, Eigen::NaturalOrdering<int>>;
    if (!solve_refined<Simplicial>(K, f, u, out.residual, out.refinements, out.seconds))
      throw NumericalError("static solve: K is singular (a floppy grain or cluster not attached to the walls)");
    out.solver = "Eigen simplicial LDLT";
  }
  out.seconds.order += order_s;
  if (!std::isfinite(out.residual) || out.residual > 1e-6) {
    char why[160];
    std::snprintf(why, sizeof why, "static solve: K is singular or too ill-conditioned (relative residual %.3g)",
                  out.residual);
    throw NumericalError(why);
  }
  out.dropped = std::move(dropped);
  out.ux.assign(g.size(), 0.0);
  out.uy.assign(g.size(), 0.0);
  out.theta.assign(g.size(), 0.0);
  for (std::size_t a = 0; a < g.size(); ++a) {
    const int d = map.dof[a];
    if (d < 0) continue;
    out.ux[a] = u[k * d];
    out.uy[a] = u[k * d + 1];
    if (k == 3) out.theta[a] = u[k * d + 2];
  }
  return out;
}

}  // namespace granwave
