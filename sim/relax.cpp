#include "sim/relax.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/interrupt.h"
#include "sim/static_solve.h"
#include "sim/stiffness.h"

namespace granwave {

namespace {
/// FIRE's largest step [s]: a tenth of the shortest pair period 2π/ω_pair (Bitzek et al. 2006 take
/// Δt_max ~ 10 Δt_MD; a pair bound, cheaper than the network's, suffices for a minimiser).
double fire_max_timestep(const Engine& e) { return 0.1 * 2.0 * M_PI / e.max_pair_frequency(); }

/// The grains' unknowns numbered in a fill-reducing order of their contact graph (grain_order,
/// as the static solve numbers them), for a factorisation in that numbering: AMD on the grains
/// instead of on the 2N unknowns: 159 against 192 ms per Newton iteration at N = 10^4 (bench/results/2026-12-22.md).
DofMap ordered_dof_map(const Engine& e) {
  const std::vector<int> order = grain_order(e.network(), make_dof_map(e.grains(), false), GrainOrdering::amd);
  return make_dof_map(e.grains(), false, nullptr, &order);
}
using NewtonSolver = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>;

double sum_sq_force(const Grains& g) {
  double s = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a)
    if (!g.is_wall[a]) s += g.fx[a] * g.fx[a] + g.fy[a] * g.fy[a];
  return s;
}
}  // namespace

RelaxResult relax_fire(Engine& e, double force_tol, long max_steps, double max_move,
                       const std::function<void(long, double)>& progress) {
  // FIRE 2.0 (Guénolé et al., Comput. Mater. Sci. 175, 109584, 2020): semi-implicit Euler with
  // the mixing after the velocity update, no dt growth for N_delay steps after a stop, half a
  // step back on P < 0, and their constants (α0 = 0.25 where FIRE 1 had 0.1).
  constexpr int n_delay = 20;
  constexpr double f_inc = 1.1, f_dec = 0.5, alpha0 = 0.25, f_alpha = 0.99;
  Grains& g = e.grains();
  const int n = static_cast<int>(g.size());
  double dt_max = fire_max_timestep(e);
  double dt = 0.5 * dt_max;
  const double dt_min = 0.02 * dt;
  double alpha = alpha0;
  long since_negative = 0;
  const double tol2 = force_tol * force_tol;
  const double move2 = max_move * max_move;
  RelaxResult res;
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  std::fill(g.omega.begin(), g.omega.end(), 0.0);
  e.compute_forces();
  const NeighborList& nl = e.neighbors();
  std::vector<double> inv_mass(n);  // [1/kg]: two divisions per grain and step were a tenth of FIRE
  for (int a = 0; a < n; ++a) inv_mass[a] = 1.0 / g.mass[a];
  for (long s = 0; s < max_steps; ++s) {
    // One pass: the largest force (squared: no hypot per grain), the power F·v and |F|².
    double fmax2 = 0.0, power = 0.0, fnorm = 0.0;
    for (int a = 0; a < n; ++a) {
      if (g.is_wall[a]) continue;
      const double f2 = g.fx[a] * g.fx[a] + g.fy[a] * g.fy[a];
      fmax2 = std::max(fmax2, f2);
      power += g.fx[a] * g.vx[a] + g.fy[a] * g.vy[a];
      fnorm += f2;
    }
    res.iterations = s;
    if (fmax2 < tol2) break;
    throw_if_interrupted();  // every step (one atomic load): an interrupt is honoured at once
    if ((s & 1023) == 0) {
      if (progress) progress(s, std::sqrt(fmax2));
      e.compute_forces();  // the per-pair record, which compute_net_forces leaves as it was
      dt_max = fire_max_timestep(e);  // stiffness grows with overlap: keep dt stable
      dt = std::min(dt, dt_max);
    }
    if (power > 0.0) {
      if (++since_negative > n_delay) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      since_negative = 0;
      if (s >= n_delay) {
        dt = std::max(dt * f_dec, dt_min);
        alpha = alpha0;
      }
      for (int a = 0; a < n; ++a) {  // half a step back: the state before the overshoot
        if (g.is_wall[a]) continue;
        g.x[a] -= 0.5 * dt * g.vx[a];
        g.y[a] -= 0.5 * dt * g.vy[a];
        g.vx[a] = g.vy[a] = 0.0;
      }
    }
    // Semi-implicit Euler: v += dt F/m, then the mixing v ← (1−α) v + α |v| F/|F|.
    double vnorm = 0.0;
    for (int a = 0; a < n; ++a) {
      if (g.is_wall[a]) continue;
      g.vx[a] += dt * inv_mass[a] * g.fx[a];
      g.vy[a] += dt * inv_mass[a] * g.fy[a];
      vnorm += g.vx[a] * g.vx[a] + g.vy[a] * g.vy[a];
    }
    const double mix = fnorm > 0.0 ? alpha * std::sqrt(vnorm / fnorm) : 0.0;
    double vmax2 = 0.0;
    for (int a = 0; a < n; ++a) {
      if (g.is_wall[a]) continue;
      g.vx[a] = (1.0 - alpha) * g.vx[a] + mix * g.fx[a];
      g.vy[a] = (1.0 - alpha) * g.vy[a] + mix * g.fy[a];
      vmax2 = std::max(vmax2, g.vx[a] * g.vx[a] + g.vy[a] * g.vy[a]);
    }
    // Cap the largest move per step (large initial overlaps would otherwise fling grains); the
    // drift also measures how far the grains went since the pair list was built (needs_rebuild's
    // rule, fused).
    const double sc = vmax2 * dt * dt > move2 ? max_move / (std::sqrt(vmax2) * dt) : 1.0;
    const Box& box = e.box();
    const bool have_list = nl.x_built.size() == g.size();
    double moved2 = 0.0;
    for (int a = 0; a < n; ++a) {
      if (!g.is_wall[a]) {
        g.vx[a] *= sc;
        g.vy[a] *= sc;
        g.x[a] = box.wrap_x(g.x[a] + dt * g.vx[a]);
        g.y[a] = box.wrap_y(g.y[a] + dt * g.vy[a]);
      }
      if (have_list) {
        const double ddx = box.dx(nl.x_built[a], g.x[a]), ddy = box.dy(nl.y_built[a], g.y[a]);
        moved2 = std::max(moved2, ddx * ddx + ddy * ddy);
      }
    }
    if (!have_list || moved2 > 0.25 * nl.skin * nl.skin) e.rebuild_neighbors();
    e.compute_net_forces();
  }
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  e.compute_forces();
  res.max_residual = e.max_residual_force();
  res.converged = res.max_residual < force_tol;
  return res;
}

double relaxed_bulk_modulus(const Engine& e) {
  const Grains& g = e.grains();
  const HertzMindlin& law = e.law();
  const DofMap map = ordered_dof_map(e);
  const int n = map.size();
  const double area = e.box().area();
  // ∂²U/∂ε² at fixed grains (Σ k_n r², the centre distances grow as r ε) and its coupling Ξ to
  // the grains, as in relax_enthalpy's border.
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(n);
  double c = 0.0;  // [J]
  const ContactNetwork& pf = e.network();
  const NeighborList& nl = pf.pairs;
  for (std::size_t q = 0; q < nl.size(); ++q) {
    if (!pf.touching(q)) continue;
    const int a = nl.i[q], b = nl.j[q];
    const double kn = law.normal_stiffness_r(pf.w[q], pf.reff[q]);
    const double r = pf.r[q];
    c += kn * r * r;
    for (int k = 0; k < 2; ++k) {
      const double s = kn * r * (k == 0 ? pf.nx[q] : pf.ny[q]);
      if (map.dof[b] >= 0) xi[2 * map.dof[b] + k] += s;
      if (map.dof[a] >= 0) xi[2 * map.dof[a] + k] -= s;
    }
  }
  double relaxed = c;
  if (n > 0) {
    Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), g, law, map, false);
    const double mean_diag = std::max(K.diagonal().sum() / n, 1e-300);
    Eigen::SparseMatrix<double> unit(n, n);
    unit.setIdentity();
    K += (1e-9 * mean_diag) * unit;  // rattlers and the translations
    NewtonSolver solver(K);
    if (solver.info() == Eigen::Success) relaxed = c - xi.dot(solver.solve(xi));
  }
  // U(ε) with the grains relaxed (the Schur complement `relaxed`): dU/dε = −2 A p, so
  // d²U/dε² = −4 A p − 2 A dp/dε, and B = −A dp/dA = −½ dp/dε = (d²U/dε² + 4 A p) / (4 A).
  return (relaxed + 4.0 * area * e.pressure()) / (4.0 * area);
}

RelaxResult relax_enthalpy(Engine& e, double pressure, double force_tol, double pressure_tol, int max_iterations) {
  Grains& g = e.grains();
  const HertzMindlin& law = e.law();
  RelaxResult res;
  e.compute_forces();
  // Levenberg–Marquardt: (K + λ·diag) Δ = F. λ shrinks after each accepted step (Newton's
  // quadratic convergence) and grows after a rejected one (towards scaled steepest descent); it
  // also keeps the solve defined with rattlers and the two translation modes.
  double shift_rel = 1e-6;  // λ / mean diagonal of K
  // The symbolic analysis (AMD ordering, elimination tree) depends only on the pattern of K, that
  // is on the contact set: redo it only when that changed (near the minimum, never).
  NewtonSolver solver;
  std::vector<int> pattern_outer, pattern_inner;
  const double start_residual = e.max_residual_force();
  for (int it = 0; it < max_iterations; ++it) {
    throw_if_interrupted();
    res.iterations = it;
    res.max_residual = e.max_residual_force();
    // Outside the basin (the contact set keeps changing) the shifted steps crawl: give up early
    // and let the caller relax further with FIRE, which is cheaper per unit of progress there.
    if (it >= 12 && res.max_residual > 1e-2 * start_residual) return res;
    const double p0 = e.pressure();
    if (res.max_residual < force_tol && std::abs(p0 - pressure) < pressure_tol * pressure) {
      res.converged = true;
      return res;
    }
    const DofMap map = ordered_dof_map(e);
    const Eigen::SparseMatrix<double> K = assemble_stiffness(e.network(), g, law, map, false);
    const int n = static_cast<int>(K.rows());
    // The border: Ξ = ∂(−F)/∂ε over the affine strain of each contact (its centre distance r
    // grows by r ε along n), and ∂²H/∂ε².
    const Box box0 = e.box();
    const double area0 = box0.area();
    Eigen::VectorXd xi = Eigen::VectorXd::Zero(n);
    double c = 2.0 * pressure * area0;  // [J]
    const ContactNetwork& pf = e.network();
    const NeighborList& nl = pf.pairs;
    for (std::size_t q = 0; q < nl.size(); ++q) {
      if (!pf.touching(q)) continue;
      const int a = nl.i[q], b = nl.j[q];
      const double r = pf.r[q];
      const double kn = law.normal_stiffness_r(pf.w[q], pf.reff[q]);
      c += kn * r * r;
      const double s = kn * r;  // [N]
      if (map.dof[b] >= 0) {
        xi[2 * map.dof[b]] += s * pf.nx[q];
        xi[2 * map.dof[b] + 1] += s * pf.ny[q];
      }
      if (map.dof[a] >= 0) {
        xi[2 * map.dof[a]] -= s * pf.nx[q];
        xi[2 * map.dof[a] + 1] -= s * pf.ny[q];
      }
    }
    Eigen::VectorXd rhs(n);
    for (std::size_t a = 0; a < g.size(); ++a) {
      const int d = map.dof[a];
      if (d < 0) continue;
      rhs[2 * d] = g.fx[a];
      rhs[2 * d + 1] = g.fy[a];
    }
    const double gp = 2.0 * area0 * (p0 - pressure);  // −∂H/∂ε [J]
    const double mean_diag = n > 0 ? std::max(K.diagonal().sum() / n, 1e-300) : 1.0;
    Eigen::SparseMatrix<double> unit(n, n);
    unit.setIdentity();
    const std::vector<double> x0 = g.x, y0 = g.y;
    // Merit for the line search: the gradient norm, the box's component as the force on a side
    // (∂H/∂(ε L)), so that both are in newtons.
    const double side0 = std::sqrt(area0);
    const double m0 = sum_sq_force(g) + (gp / side0) * (gp / side0);
    const double h0 = e.potential_energy() + pressure * area0;
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      const Eigen::SparseMatrix<double> Ks = K + (shift_rel * mean_diag) * unit;
      const bool same = Ks.nonZeros() == static_cast<Eigen::Index>(pattern_inner.size()) &&
                        std::equal(pattern_outer.begin(), pattern_outer.end(), Ks.outerIndexPtr()) &&
                        std::equal(pattern_inner.begin(), pattern_inner.end(), Ks.innerIndexPtr());
      if (!same) {
        solver.analyzePattern(Ks);
        pattern_outer.assign(Ks.outerIndexPtr(), Ks.outerIndexPtr() + n + 1);
        pattern_inner.assign(Ks.innerIndexPtr(), Ks.innerIndexPtr() + Ks.nonZeros());
      }
      solver.factorize(Ks);
      if (solver.info() == Eigen::Success) {
        const Eigen::VectorXd y1 = solver.solve(rhs), y2 = solver.solve(xi);
        const double schur = c - xi.dot(y2);  // [J]: the relaxed box stiffness, > 0 when stable
        if (schur > 0.0) {
          double eps = (gp - xi.dot(y1)) / schur;
          Eigen::VectorXd u = y1 - eps * y2;
          // A strain past 1 % is far outside the quadratic model: shorten the whole step.
          constexpr double max_strain = 1e-2;
          if (std::abs(eps) > max_strain) {
            u *= max_strain / std::abs(eps);
            eps = std::copysign(max_strain, eps);
          }
          // Backtracking along the Newton direction first (force evaluations only), then, if
          // that fails, a larger shift (a new factorisation).
          for (double step = 1.0; step > 0.1 && !accepted; step *= 0.5) {
            const double de = step * eps;
            Box box = box0;
            box.lx *= 1.0 + de;
            box.ly *= 1.0 + de;
            for (std::size_t a = 0; a < g.size(); ++a) {
              const int d = map.dof[a];
              const double ux = d < 0 ? 0.0 : step * u[2 * d], uy = d < 0 ? 0.0 : step * u[2 * d + 1];
              g.x[a] = box.wrap_x((1.0 + de) * x0[a] + ux);
              g.y[a] = box.wrap_y((1.0 + de) * y0[a] + uy);
            }
            e.set_box(box);
            e.compute_forces();
            const double gp1 = 2.0 * box.area() * (e.pressure() - pressure);
            const double side1 = std::sqrt(box.area());
            const double m1 = sum_sq_force(g) + (gp1 / side1) * (gp1 / side1);
            const double h1 = e.potential_energy() + pressure * box.area();
            // A lower gradient, or (far from the minimum) a lower enthalpy (Armijo, c = 1e-4).
            accepted = m1 < m0 || h1 < h0 - 1e-4 * step * (rhs.dot(u) + gp * eps);
          }
        }
      }
      if (!accepted) {
        g.x = x0;
        g.y = y0;
        e.set_box(box0);
        shift_rel = std::min(1e6, shift_rel * 100.0);
      }
    }
    if (!accepted) {
      e.compute_forces();
      res.max_residual = e.max_residual_force();
      return res;  // not converged: the caller relaxes with FIRE and tries again
    }
    shift_rel = std::max(1e-12, shift_rel * 0.1);
  }
  e.compute_forces();
  res.max_residual = e.max_residual_force();
  res.converged = res.max_residual < force_tol && std::abs(e.pressure() - pressure) < pressure_tol * pressure;
  return res;
}

}  // namespace granwave
