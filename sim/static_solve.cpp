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
  // Symmetric diagonal scaling S K S with S = |diag K|^{-1/2}: translations [N/m] and rotations
  // [N·m] become alike, pivots O(1). It changes the conditioning, not the solution, and needs no
  // shift (none is added: a shift would move the answer).
  const Eigen::Index n = K.rows();
  Eigen::VectorXd s(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const double d = std::abs(K.coeff(r, r));
    s[r] = d > 0.0 ? 1.0 / std::sqrt(d) : 1.0;
  }
  const Eigen::SparseMatrix<double> Ks = s.asDiagonal() * K * s.asDiagonal();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  const int k = map.per_grain;
  f[k * map.dof[force.grain]] = force.fx;
  f[k * map.dof[force.grain] + 1] = force.fy;
  const Eigen::VectorXd fs = s.asDiagonal() * f;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(Ks);
  if (solver.info() != Eigen::Success)
    throw NumericalError("static solve: K is singular (a floppy grain or cluster not attached to the walls)");
  // Iterative refinement on the unshifted system: each step gains the digits the factorisation
  // lost, until the residual stops falling.
  Eigen::VectorXd v = solver.solve(fs);
  Eigen::VectorXd res = fs - Ks * v;
  StaticSolution out;
  double last = res.norm();
  for (int it = 0; it < 8 && last > 0.0; ++it) {
    const Eigen::VectorXd v2 = v + solver.solve(res);
    const Eigen::VectorXd res2 = fs - Ks * v2;
    if (!(res2.norm() < last)) break;
    v = v2;
    res = res2;
    last = res.norm();
    out.refinements = it + 1;
  }
  const Eigen::VectorXd u = s.asDiagonal() * v;
  const double fn = f.norm();
  out.residual = fn > 0.0 ? (f - K * u).norm() / fn : 0.0;
  if (!std::isfinite(out.residual) || out.residual > 1e-6)
  {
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
