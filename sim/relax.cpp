#include "sim/relax.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "sim/interrupt.h"
#include "sim/stiffness.h"

namespace granwave {

namespace {
/// FIRE's largest step [s]: a tenth of the shortest pair period 2π/ω_pair (Bitzek et al. 2006 take
/// Δt_max ~ 10 Δt_MD; a pair bound, cheaper than the network's, suffices for a minimiser).
double fire_max_timestep(const Engine& e) { return 0.1 * 2.0 * M_PI / e.max_pair_frequency(); }

double sum_sq_force(const Grains& g) {
  double s = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a)
    if (!g.is_wall[a]) s += g.fx[a] * g.fx[a] + g.fy[a] * g.fy[a];
  return s;
}
}  // namespace

RelaxResult relax_fire(Engine& e, double force_tol, long max_steps, double max_move,
                       const std::function<void(long, double)>& progress) {
  // FIRE constants from Bitzek et al. (2006), Table I.
  constexpr int n_min = 5;
  constexpr double f_inc = 1.1, f_dec = 0.5, alpha0 = 0.1, f_alpha = 0.99;
  Grains& g = e.grains();
  const int n = static_cast<int>(g.size());
  const EngineOptions saved = e.options();
  double dt_max = fire_max_timestep(e);
  double dt = 0.5 * dt_max;
  double alpha = alpha0;
  long since_negative = 0;
  RelaxResult res;
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  std::fill(g.omega.begin(), g.omega.end(), 0.0);
  e.compute_forces();
  for (long s = 0; s < max_steps; ++s) {
    res.max_residual = e.max_residual_force();
    res.iterations = s;
    if (res.max_residual < force_tol) {
      res.converged = true;
      break;
    }
    throw_if_interrupted();  // every step (one atomic load): an interrupt is honoured at once
    if ((s & 1023) == 0) {
      if (progress) progress(s, res.max_residual);
      dt_max = fire_max_timestep(e);  // stiffness grows with overlap: keep dt stable
      dt = std::min(dt, dt_max);
    }
    double power = 0.0, vnorm = 0.0, fnorm = 0.0;
    for (int a = 0; a < n; ++a) {
      if (g.is_wall[a]) continue;
      power += g.fx[a] * g.vx[a] + g.fy[a] * g.vy[a];
      vnorm += g.vx[a] * g.vx[a] + g.vy[a] * g.vy[a];
      fnorm += g.fx[a] * g.fx[a] + g.fy[a] * g.fy[a];
    }
    vnorm = std::sqrt(vnorm);
    fnorm = std::sqrt(fnorm);
    if (power > 0.0) {
      const double mix = fnorm > 0.0 ? alpha * vnorm / fnorm : 0.0;
      for (int a = 0; a < n; ++a) {
        g.vx[a] = (1.0 - alpha) * g.vx[a] + mix * g.fx[a];
        g.vy[a] = (1.0 - alpha) * g.vy[a] + mix * g.fy[a];
      }
      if (++since_negative > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      since_negative = 0;
      dt *= f_dec;
      alpha = alpha0;
      std::fill(g.vx.begin(), g.vx.end(), 0.0);
      std::fill(g.vy.begin(), g.vy.end(), 0.0);
    }
    // Cap the largest move per step (large initial overlaps would otherwise fling grains).
    double vmax = 0.0;
    for (int a = 0; a < n; ++a) vmax = std::max(vmax, std::hypot(g.vx[a], g.vy[a]));
    if (vmax * dt > max_move) {
      const double sc = max_move / (vmax * dt);
      for (int a = 0; a < n; ++a) {
        g.vx[a] *= sc;
        g.vy[a] *= sc;
      }
    }
    e.set_timestep(dt);
    e.step();
  }
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  e.set_timestep(saved.dt);
  e.compute_forces();
  res.max_residual = e.max_residual_force();
  res.converged = res.max_residual < force_tol;
  return res;
}

RelaxResult relax_newton(Engine& e, double force_tol, int max_iterations) {
  Grains& g = e.grains();
  const Box& box = e.box();
  RelaxResult res;
  e.compute_forces();
  // Levenberg–Marquardt: (K + λ·diag) Δ = F. λ shrinks after each accepted step (Newton's
  // quadratic convergence) and grows after a rejected one (towards scaled steepest descent).
  double shift_rel = 1e-6;
  int rejected = 0;
  for (int it = 0; it < max_iterations; ++it) {
    throw_if_interrupted();
    res.iterations = it;
    res.max_residual = e.max_residual_force();
    if (res.max_residual < force_tol) {
      res.converged = true;
      return res;
    }
    const DofMap map = make_dof_map(e, false);
    Eigen::SparseMatrix<double> K = assemble_stiffness(e, map, false);
    double mean_diag = 0.0;
    int nz = 0;
    for (int r = 0; r < K.rows(); ++r)
      if (K.coeff(r, r) > 0.0) {
        mean_diag += K.coeff(r, r);
        ++nz;
      }
    mean_diag = nz ? mean_diag / nz : 1.0;
    Eigen::VectorXd rhs(map.size());
    for (std::size_t a = 0; a < g.size(); ++a) {
      const int d = map.dof[a];
      if (d < 0) continue;
      rhs[2 * d] = g.fx[a];
      rhs[2 * d + 1] = g.fy[a];
    }
    const std::vector<double> x0 = g.x, y0 = g.y;
    const double f0 = sum_sq_force(g);
    const double u0 = e.potential_energy();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    solver.analyzePattern(K);
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Eigen::SparseMatrix<double> Ks = K;
      for (int r = 0; r < Ks.rows(); ++r) Ks.coeffRef(r, r) += shift_rel * mean_diag;
      solver.factorize(Ks);
      if (solver.info() == Eigen::Success) {
        const Eigen::VectorXd dx = solver.solve(rhs);
        for (std::size_t a = 0; a < g.size(); ++a) {
          const int d = map.dof[a];
          if (d < 0) continue;
          g.x[a] = box.wrap_x(x0[a] + dx[2 * d]);
          g.y[a] = box.wrap_y(y0[a] + dx[2 * d + 1]);
        }
        if (needs_rebuild(g, box, e.neighbors())) e.rebuild_neighbors();
        e.compute_forces();
        // Accept a lower residual, or (far from equilibrium) a lower energy (Armijo, c = 1e-4).
        const double descent = rhs.dot(dx);
        accepted = sum_sq_force(g) < f0 || e.potential_energy() < u0 - 1e-4 * descent;
      }
      if (!accepted) {
        g.x = x0;
        g.y = y0;
        shift_rel = std::min(1e6, shift_rel * 100.0);
        ++rejected;
      }
    }
    if (!accepted) {
      e.rebuild_neighbors();
      e.compute_forces();
      res.max_residual = e.max_residual_force();
      return res;  // not converged: the caller falls back to FIRE
    }
    shift_rel = std::max(1e-12, shift_rel * 0.1);
  }
  res.max_residual = e.max_residual_force();
  res.converged = res.max_residual < force_tol;
  return res;
}

}  // namespace granwave
