#include "sim/static_solve.h"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/errors.h"
#include "sim/stiffness.h"

namespace granwave {

StaticSolution solve_static_response(const Grains& reference, const Box& box, const Material& material,
                                     bool friction, const PointForce& force,
                                     const std::vector<std::uint8_t>& rattlers) {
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
  const DofMap map = make_dof_map(e, friction, &dropped);
  const Eigen::SparseMatrix<double> K = assemble_stiffness(e, map, friction);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  const int k = map.per_grain;
  f[k * map.dof[force.grain]] = force.fx;
  f[k * map.dof[force.grain] + 1] = force.fy;
  // No shift and no scaling, so nothing changes the answer: LDLᵀ needs only non-zero pivots (with
  // rattlers and their contacts out, K of the packings measured is even positive definite), and
  // it is not affected by the different units of the translation [N/m] and rotation [N·m] rows
  // (a symmetric diagonal scaling commutes with the factorisation). Eigen's
  // simplicial LDLᵀ with AMD ordering was the fastest of the solvers measured at N = 1e4
  // (bench/bench_static_solve.cpp).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(K);
  if (solver.info() != Eigen::Success)
    throw NumericalError("static solve: K is singular (a floppy grain or cluster not attached to the walls)");
  // Iterative refinement on the same system: each step regains digits lost to round-off; stop
  // when a step no longer halves the residual.
  Eigen::VectorXd u = solver.solve(f);
  Eigen::VectorXd res = f - K * u;
  StaticSolution out;
  double last = res.norm();
  for (int it = 0; it < 4 && last > 0.0; ++it) {
    const Eigen::VectorXd u2 = u + solver.solve(res);
    const Eigen::VectorXd res2 = f - K * u2;
    const double now = res2.norm();
    if (!(now < last)) break;
    u = u2;
    res = res2;
    out.refinements = it + 1;
    const bool halved = now < 0.5 * last;
    last = now;
    if (!halved) break;
  }
  const double fn = f.norm();
  out.residual = fn > 0.0 ? last / fn : 0.0;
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
