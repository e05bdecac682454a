#include "sim/static_solve.h"

#include <Eigen/SparseCholesky>
#ifdef GRANWAVE_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>

#include "sim/errors.h"
#include "sim/stiffness.h"

namespace granwave {

namespace {

/// CPU seconds of the calling thread since the last call (the first: since construction): on a
/// loaded machine they still say where the time goes, where wall time does not.
class Lap {
 public:
  double operator()() {
    const double now = seconds();
    const double s = now - last_;
    last_ = now;
    return s;
  }

 private:
  static double seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double last_ = seconds();
};

/// Above this many unknowns CHOLMOD's supernodal LLᵀ (BLAS-3 on dense blocks of the factor) beats
/// Eigen's simplicial LDLᵀ; below, the simplicial one is faster. CPU time of factorisation + one
/// solve, one thread (bench/bench_static_solve.cpp): 19 k unknowns 45 vs 59 ms, 29 k 110 vs
/// 126 ms; 78 k 432 vs 370 ms, 117 k 2.4 vs 0.93 s, 264 k 9.7 vs 2.6 s (Eigen vs CHOLMOD).
constexpr Eigen::Index kSupernodalFrom = 60000;

/// x with K x = b, refined on the same factorisation until a step no longer halves the residual;
/// false if the factorisation failed.
template <class Solver>
bool solve_refined(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& f, Eigen::VectorXd& u,
                   double& residual, int& refinements, StaticTiming& seconds) {
  Lap lap;
  Solver solver;
  solver.analyzePattern(K);
  seconds.order = lap();
  if (solver.info() != Eigen::Success) return false;
  solver.factorize(K);
  seconds.factor = lap();
  if (solver.info() != Eigen::Success) return false;
  u = solver.solve(f);
  Eigen::VectorXd res = f - K * u;
  seconds.solve = lap();
  double last = res.norm();
  refinements = 0;
  for (int it = 0; it < 4 && last > 0.0; ++it) {
    const Eigen::VectorXd u2 = u + solver.solve(res);
    const Eigen::VectorXd res2 = f - K * u2;
    const double now = res2.norm();
    if (!(now < last)) break;
    u = u2;
    res = res2;
    refinements = it + 1;
    const bool halved = now < 0.5 * last;
    last = now;
    if (!halved) break;
  }
  seconds.refine = lap();
  const double fn = f.norm();
  residual = fn > 0.0 ? last / fn : 0.0;
  return true;
}

}  // namespace

StaticSolution solve_static_response(const Grains& reference, const Box& box, const Material& material,
                                     bool friction, const PointForce& force,
                                     const std::vector<std::uint8_t>& rattlers, long supernodal_from) {
  Lap lap;
  StaticSolution out;
  Grains g = reference;
  Material m = material;
  if (!friction) m.friction = 0.0;
  EngineOptions opt;
  opt.friction = friction;
  opt.dt = 1.0;
  Engine e(g, box, m, opt);
  // Rattlers and grains with no force-bearing contact carry nothing: they leave the network with
  // their (near-zero) contacts, and stay at u = 0.
  std::vector<std::uint8_t> dropped(g.size(), 1);
  for (std::size_t p = 0; p < e.neighbors().size(); ++p)
    if (e.pair_forces().fn[p] > 0.0) dropped[e.neighbors().i[p]] = dropped[e.neighbors().j[p]] = 0;
  for (std::size_t a = 0; a < rattlers.size() && a < g.size(); ++a)
    if (rattlers[a]) dropped[a] = 1;
  for (std::size_t a = 0; a < g.size(); ++a)
    if (g.is_wall[a]) dropped[a] = 0;
  if (force.grain < 0 || force.grain >= static_cast<int>(g.size()) || g.is_wall[force.grain] || dropped[force.grain])
    throw InputError("key 'run.force_grain': grain " + std::to_string(force.grain) +
                     " is a wall grain, a rattler or has no force-bearing contact: it cannot transmit the force");
  out.seconds.network = lap();
  const DofMap map = make_dof_map(e, friction, &dropped);
  const Eigen::SparseMatrix<double> K = assemble_stiffness(e, map, friction);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  const int k = map.per_grain;
  f[k * map.dof[force.grain]] = force.fx;
  f[k * map.dof[force.grain] + 1] = force.fy;
  out.seconds.assemble = lap();
  // No shift and no scaling, so nothing changes the answer: LDLᵀ needs only non-zero pivots (with
  // rattlers and their contacts out, K of the packings measured is even positive definite), and
  // it is not affected by the different units of the translation [N/m] and rotation [N·m] rows
  // (a symmetric diagonal scaling commutes with the factorisation). Eigen's simplicial LDLᵀ with
  // AMD ordering for small systems, CHOLMOD's supernodal LLᵀ for large ones (when built with
  // SuiteSparse); a K that is not positive definite falls back to LDLᵀ.
  Eigen::VectorXd u;
  bool solved = false;
  using Matrix = Eigen::SparseMatrix<double>;
#ifndef GRANWAVE_HAVE_CHOLMOD
  (void)supernodal_from;
#else
  if (K.rows() >= (supernodal_from < 0 ? kSupernodalFrom : supernodal_from)) {
    solved = solve_refined<Eigen::CholmodSupernodalLLT<Matrix>>(K, f, u, out.residual, out.refinements, out.seconds);
    out.solver = "CHOLMOD supernodal LLT";
  }
#endif
  if (!solved) {
    if (!solve_refined<Eigen::SimplicialLDLT<Matrix>>(K, f, u, out.residual, out.refinements, out.seconds))
      throw NumericalError("static solve: K is singular (a floppy grain or cluster not attached to the walls)");
    out.solver = "Eigen simplicial LDLT";
  }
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
