#include "sim/frictional_prepare.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "sim/compression.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "sim/random.h"
#include "sim/stiffness.h"

namespace granwave {

namespace {

/// φ of the gas the compression starts from: below the jamming point of any μ (frictionless
/// bidisperse discs jam near 0.84, infinitely rough ones near 0.77), so it relaxes to no contact.
constexpr double gas_fraction = 0.70;

/// Uniformly random centres (overlaps allowed, relaxed away frictionlessly afterwards), half small
/// and half large grains in a random order, in a periodic box at φ = gas_fraction.
void random_gas(const PackingSpec& spec, const Material& mat, Grains& g, Box& box) {
  Random rng(spec.seed);
  const std::vector<double> radii = bidisperse_radii(spec, rng);
  double area = 0.0;
  for (double r : radii) area += M_PI * r * r;
  box.lx = std::sqrt(area / gas_fraction / spec.aspect);
  box.ly = box.lx * spec.aspect;
  box.periodic_y = true;
  g = Grains{};
  for (int a = 0; a < spec.n_grains; ++a) {
    const double x = rng.uniform() * box.lx, y = rng.uniform() * box.ly;
    g.add(x, y, radii[a], mat.density);
  }
}

/// Σ over mobile grains of |F|² + (τ/R)² [N²]: the merit of the Newton's steps.
double sum_sq_residual(const Grains& g) {
  double s = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    const double t = g.torque[a] / g.radius[a];
    s += g.fx[a] * g.fx[a] + g.fy[a] * g.fy[a] + t * t;
  }
  return s;
}

/// A contact at the Coulomb cap slides on: its tangential force follows μ f_n, not the slip, so
/// its tangent has no Mindlin spring. Takes k_t s sᵀ (s the slip row of the contact over
/// (x, y, θ) of both grains, as in sim/stiffness.cpp) out of K for those contacts; with the sticking
/// spring left in, the Newton converged only linearly and crawled near 1e-6 ⟨f⟩ at μ_prep = 0.1.
/// (The coupling μ ∂f_n/∂w of the cap to the overlap is left out: it would make K unsymmetric.)
void remove_sliding_springs(const Engine& e, const DofMap& map, Eigen::SparseMatrix<double>& K) {
  const Grains& g = e.grains();
  const ContactNetwork& pf = e.network();
  const NeighborList& nl = pf.pairs;
  const HertzMindlin& law = e.law();
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (!pf.touching(p) || std::abs(pf.ft[p]) < (1.0 - 1e-9) * law.mu() * pf.fn[p]) continue;
    const int a = nl.i[p], b = nl.j[p];
    const double tx = -pf.ny[p], ty = pf.nx[p];
    const double kt = law.tangential_stiffness(pf.w[p], pf.reff[p]);
    const int grain[2] = {a, b};
    const double row[2][3] = {{-tx, -ty, -(g.radius[a] - pf.w[p])}, {tx, ty, -(g.radius[b] - pf.w[p])}};
    for (int u = 0; u < 2; ++u) {
      const int du = map.dof[grain[u]];
      if (du < 0) continue;
      for (int v = 0; v < 2; ++v) {
        const int dv = map.dof[grain[v]];
        if (dv < 0) continue;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) K.coeffRef(3 * du + i, 3 * dv + j) -= kt * row[u][i] * row[v][j];
      }
    }
  }
}

}  // namespace

double max_frictional_residual(const Engine& e) {
  const Grains& g = e.grains();
  double m2 = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    const double t = g.torque[a] / g.radius[a];
    m2 = std::max({m2, g.fx[a] * g.fx[a] + g.fy[a] * g.fy[a], t * t});
  }
  return std::sqrt(m2);
}

RelaxResult relax_frictional_fire(Engine& e, double force_tol, long max_steps, double max_move) {
  // FIRE 1's constants (Bitzek et al. 2006); the step is the engine's velocity Verlet, stable for
  // ω dt < 2, so dt_max = 0.25 · 2π/ω_max (the network's bound with rotations) keeps a margin.
  constexpr int n_delay = 5;
  constexpr double f_inc = 1.1, f_dec = 0.5, alpha0 = 0.1, f_alpha = 0.99, safety = 0.25;
  Grains& g = e.grains();
  const int n = static_cast<int>(g.size());
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  std::fill(g.omega.begin(), g.omega.end(), 0.0);
  e.compute_forces();
  auto bound = [&] { return safe_timestep(e.network(), g, e.law(), e.options().friction, safety); };
  double dt_max = bound();
  double dt = 0.2 * dt_max;
  double alpha = alpha0;
  long since_negative = 0;
  RelaxResult res;
  for (long s = 0; s < max_steps; ++s) {
    res.iterations = s;
    if (max_frictional_residual(e) < force_tol) break;
    throw_if_interrupted();
    if ((s & 1023) == 1023) {
      dt_max = bound();  // stiffness grows with overlap
      dt = std::min(dt, dt_max);
    }
    double power = 0.0, vnorm = 0.0, fnorm = 0.0;
    for (int a = 0; a < n; ++a) {
      if (g.is_wall[a]) continue;
      const double r = g.radius[a];
      power += g.fx[a] * g.vx[a] + g.fy[a] * g.vy[a] + g.torque[a] * g.omega[a];
      vnorm += g.vx[a] * g.vx[a] + g.vy[a] * g.vy[a] + (g.omega[a] * r) * (g.omega[a] * r);
      fnorm += g.fx[a] * g.fx[a] + g.fy[a] * g.fy[a] + (g.torque[a] / r) * (g.torque[a] / r);
    }
    if (power > 0.0) {
      if (++since_negative > n_delay) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
      const double mix = fnorm > 0.0 ? alpha * std::sqrt(vnorm / fnorm) : 0.0;
      for (int a = 0; a < n; ++a) {
        if (g.is_wall[a]) continue;
        const double r = g.radius[a];
        g.vx[a] = (1.0 - alpha) * g.vx[a] + mix * g.fx[a];
        g.vy[a] = (1.0 - alpha) * g.vy[a] + mix * g.fy[a];
        g.omega[a] = (1.0 - alpha) * g.omega[a] + mix * g.torque[a] / (r * r);
      }
    } else {
      since_negative = 0;
      dt *= f_dec;
      alpha = alpha0;
      std::fill(g.vx.begin(), g.vx.end(), 0.0);
      std::fill(g.vy.begin(), g.vy.end(), 0.0);
      std::fill(g.omega.begin(), g.omega.end(), 0.0);
    }
    // The largest move of a centre or a contact point in the coming step, capped.
    double vmax2 = 0.0;
    for (int a = 0; a < n; ++a) {
      if (g.is_wall[a]) continue;
      const double wr = g.omega[a] * g.radius[a];
      vmax2 = std::max({vmax2, g.vx[a] * g.vx[a] + g.vy[a] * g.vy[a], wr * wr});
    }
    if (vmax2 * dt * dt > max_move * max_move) {
      const double sc = max_move / (std::sqrt(vmax2) * dt);
      for (int a = 0; a < n; ++a) {
        g.vx[a] *= sc;
        g.vy[a] *= sc;
        g.omega[a] *= sc;
      }
    }
    e.set_timestep(dt);
    e.step();  // advances the springs by this step's slip
  }
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  std::fill(g.omega.begin(), g.omega.end(), 0.0);
  e.compute_forces();
  res.max_residual = max_frictional_residual(e);
  res.converged = res.max_residual < force_tol;
  return res;
}

RelaxResult relax_frictional_newton(Engine& e, double force_tol, int max_iterations) {
  Grains& g = e.grains();
  const HertzMindlin& law = e.law();
  const std::size_t ng = g.size();
  RelaxResult res;
  e.compute_forces();
  double shift = 1e-6;  // λ, relative to each diagonal entry of K (Marquardt: unit-free)
  for (int it = 0; it < max_iterations; ++it) {
    throw_if_interrupted();
    res.iterations = it;
    res.max_residual = max_frictional_residual(e);
    if (res.max_residual < force_tol) {
      res.converged = true;
      return res;
    }
    // Grains without a force-bearing contact are out (their rows of K are zero).
    std::vector<std::uint8_t> drop(ng, 1);
    const ContactNetwork& net0 = e.network();
    for (std::size_t p = 0; p < net0.size(); ++p)
      if (net0.touching(p)) drop[net0.pairs.i[p]] = drop[net0.pairs.j[p]] = 0;
    const DofMap map = make_dof_map(g, true, &drop);
    Eigen::SparseMatrix<double> K = assemble_stiffness(net0, g, law, map, true);
    const Eigen::VectorXd diag = K.diagonal();  // the shift's scale: of the sticking K, never 0
    remove_sliding_springs(e, map, K);
    const int nk = static_cast<int>(K.rows());
    Eigen::VectorXd rhs(nk);
    for (std::size_t a = 0; a < ng; ++a) {
      const int d = map.dof[a];
      if (d < 0) continue;
      rhs[3 * d] = g.fx[a];
      rhs[3 * d + 1] = g.fy[a];
      rhs[3 * d + 2] = g.torque[a];
    }
    const std::vector<double> x0 = g.x, y0 = g.y;
    const NeighborList saved = e.neighbors();
    const double m0 = sum_sq_residual(g);
    bool accepted = false;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      Eigen::SparseMatrix<double> Ks = K;
      for (int k = 0; k < nk; ++k) Ks.coeffRef(k, k) += shift * std::max(diag[k], 0.0);
      solver.compute(Ks);
      if (solver.info() != Eigen::Success) {
        shift = std::min(1e6, shift * 100.0);
        continue;
      }
      const Eigen::VectorXd u = solver.solve(rhs);
      auto du = [&](std::size_t a, int c) { return map.dof[a] < 0 ? 0.0 : u[3 * map.dof[a] + c]; };
      const Box& box = e.box();
      for (std::size_t a = 0; a < ng; ++a) {
        if (map.dof[a] < 0) continue;
        g.x[a] = box.wrap_x(x0[a] + du(a, 0));
        g.y[a] = box.wrap_y(y0[a] + du(a, 1));
      }
      const bool rebuilt = needs_rebuild(g, box, e.neighbors());
      if (rebuilt) e.rebuild_neighbors();  // carries the springs
      e.compute_forces();
      // The springs advanced by the slip of the step at the new geometry, capped (Engine::step's
      // rule with v dt = u); an open contact drops its spring.
      NeighborList& nl = e.neighbors();
      const ContactNetwork& pf = e.network();
      for (std::size_t p = 0; p < nl.size(); ++p) {
        if (!pf.touching(p)) {
          nl.ft[p] = 0.0;
          continue;
        }
        const int a = nl.i[p], b = nl.j[p];
        const double tx = -pf.ny[p], ty = pf.nx[p];
        const double la = g.radius[a] - pf.w[p], lb = g.radius[b] - pf.w[p];
        const double slip = (du(b, 0) - du(a, 0)) * tx + (du(b, 1) - du(a, 1)) * ty - (du(a, 2) * la + du(b, 2) * lb);
        nl.ft[p] = law.tangential_force(nl.ft[p], slip, pf.w[p], pf.reff[p], pf.fn[p]);
      }
      e.compute_forces();
      if (sum_sq_residual(g) < m0) {
        accepted = true;
      } else {
        g.x = x0;
        g.y = y0;
        if (rebuilt) {
          e.neighbors() = saved;
          e.rebuild_neighbors();
        } else {
          e.neighbors().ft = saved.ft;
        }
        e.compute_forces();
        shift = std::min(1e6, shift * 100.0);
      }
    }
    if (!accepted) {
      res.max_residual = max_frictional_residual(e);
      return res;
    }
    shift = std::max(1e-12, shift * 0.1);
  }
  res.max_residual = max_frictional_residual(e);
  res.converged = res.max_residual < force_tol;
  return res;
}

Packing prepare_frictional_packing(const PackingSpec& spec, const Material& material, const ProgressFn& progress) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  auto report = [&](const std::string& stage, double frac, const std::string& status) {
    if (progress) progress(stage, frac, status);
  };
  check_packing_spec(spec, material);
  if (spec.tile_x > 1 || spec.tile_y > 1)
    throw InputError("key 'packing.tile_x'/'packing.tile_y': a frictional packing (packing.friction > 0) cannot be "
                     "tiled (its spring state would need the periodic images); set both to 1 and raise n_grains");
  Packing out;
  PackingStats& st = out.stats;
  Material mat = material;
  mat.friction = spec.friction;
  random_gas(spec, mat, out.grains, out.box);
  EngineOptions opt;
  opt.friction = false;
  opt.dt = 1.0;  // FIRE sets its own
  Engine e(out.grains, out.box, mat, opt);
  const double d_mean = spec.radius_small + spec.radius_large;
  const double f_scale = spec.pressure * d_mean / std::sqrt(3.0);  // triangular-lattice ⟨f⟩ [N]
  const double max_move = 0.05 * spec.radius_small;                // [m]
  const long fire_steps = 200000;
  // The gas, frictionless: at φ = 0.70 FIRE takes the overlaps away (no contact is left to carry).
  RelaxResult r = relax_fire(e, 1e-6 * f_scale, fire_steps, max_move);
  st.compress_fire_steps += static_cast<int>(r.iterations);
  report("gas", 1.0, "relaxed " + std::to_string(spec.n_grains) + " grains at phi = 0.70");
  e.set_friction(spec.friction);
  std::fill(e.neighbors().ft.begin(), e.neighbors().ft.end(), 0.0);

  // Quenched at each step well enough that the next compression starts near rest (a quasi-static
  // compression); near the target, to the Newton's basin.
  const double step_tol = 1e-3 * f_scale;
  const double near_tol = 1e-4 * f_scale;
  const double newton_band = 0.5;
  const double target23 = std::pow(spec.pressure, 2.0 / 3.0);
  double phi = packing_fraction(e.grains(), e.box());
  double phi_unjammed = phi;
  std::vector<std::pair<double, double>> jammed;  // (φ, p^{2/3}) of equilibrated states
  int outer = 0;
  bool done = false;
  char line[240];
  for (; outer < spec.max_outer_iterations && !done; ++outer) {
    if (jammed.empty()) {
      phi += spec.fraction_step;
    } else if (jammed.size() == 1) {  // from the jamming estimate, p^{2/3} linear in φ − φ_J
      const double slope = jammed[0].second / std::max(jammed[0].first - phi_unjammed, 1e-6);
      phi = jammed[0].first + (target23 - jammed[0].second) / slope;
    } else {  // secant through the last two
      const auto [p1, q1] = jammed[jammed.size() - 2];
      const auto [p2, q2] = jammed.back();
      phi = q2 != q1 ? p2 + (target23 - q2) * (p2 - p1) / (q2 - q1) : p2 + 1e-4;
    }
    if (!jammed.empty()) phi = std::clamp(phi, jammed.back().first - 0.02, jammed.back().first + 0.02);
    compress_to(e, phi);
    r = relax_frictional_fire(e, step_tol, fire_steps, max_move);
    (jammed.empty() ? st.compress_fire_steps : st.servo_fire_steps) += static_cast<int>(r.iterations);
    double p = e.pressure();
    if (p < 1e-3 * spec.pressure) {
      std::snprintf(line, sizeof line, "phi=%.5f unjammed (p=%.3g N/m) after %ld FIRE steps, %.1f s", phi, p,
                    r.iterations, elapsed());
      report("compress", 0.0, line);
      phi_unjammed = phi;
      jammed.clear();
      continue;
    }
    double rel = std::abs(p - spec.pressure) / spec.pressure;
    if (rel < newton_band) {
      r = relax_frictional_fire(e, near_tol, fire_steps, max_move);
      st.servo_fire_steps += static_cast<int>(r.iterations);
      for (int pass = 0; pass < 3; ++pass) {
        const double tol = std::max(spec.force_tolerance, round_off_floor(e)) * e.mean_contact_force();
        const RelaxResult nr = relax_frictional_newton(e, tol, 60);
        st.newton_iterations += static_cast<int>(nr.iterations);
        if (nr.converged) break;
        // Stalled (the contact set or the sliding set changing): quench further, then again.
        r = relax_frictional_fire(e, 0.1 * near_tol, fire_steps, max_move);
        st.servo_fire_steps += static_cast<int>(r.iterations);
      }
      p = e.pressure();
      rel = std::abs(p - spec.pressure) / spec.pressure;
      const double fbar = e.mean_contact_force();
      const double floor = std::max(spec.force_tolerance, round_off_floor(e));
      const bool force_ok = fbar > 0.0 && max_frictional_residual(e) <= floor * fbar;
      std::snprintf(line, sizeof line, "phi=%.6f p=%.6g N/m (|dp|/p=%.2e) residual=%.2e <f>, %.1f s", phi, p, rel,
                    fbar > 0.0 ? max_frictional_residual(e) / fbar : 0.0, elapsed());
      report("newton", 0.0, line);
      done = force_ok && rel < spec.pressure_tolerance;
    } else {
      std::snprintf(line, sizeof line, "phi=%.6f p=%.6g N/m (|dp|/p=%.2e) after %ld FIRE steps, %.1f s", phi, p, rel,
                    r.iterations, elapsed());
      report("servo", 0.0, line);
    }
    jammed.emplace_back(packing_fraction(e.grains(), e.box()), std::pow(p, 2.0 / 3.0));
  }
  if (!done)
    throw NumericalError("frictional preparation did not reach the target pressure and force tolerance within "
                         "packing.max_outer_iterations");
  out.box = e.box();
  const double cell_pressure = e.pressure();
  std::vector<TangentialSpring> springs = springs_of(e.network());
  if (spec.walls) {
    const double t = spec.wall_thickness > 0.0 ? spec.wall_thickness : 2.0 * std::max(spec.radius_small, spec.radius_large);
    freeze_walls(out.grains, out.box, t);
  }
  const std::vector<std::size_t> order = spatial_order(out.grains, out.box);
  out.grains.permute(order);
  std::vector<std::size_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
  springs = renumber_springs(springs, new_index);
  springs.erase(std::remove_if(springs.begin(), springs.end(),
                               [&](const TangentialSpring& s) { return out.grains.is_wall[s.i] && out.grains.is_wall[s.j]; }),
                springs.end());
  out.springs = springs;

  const PackingStats phases = st;
  out.stats = measure_packing(out.grains, out.box, material, spec.rattler_min_contacts, &out.rattler);
  out.stats.compress_fire_steps = phases.compress_fire_steps;
  out.stats.servo_fire_steps = phases.servo_fire_steps;
  out.stats.newton_iterations = phases.newton_iterations;
  out.stats.pressure = cell_pressure;
  out.stats.outer_iterations = outer;
  out.stats.friction = spec.friction;
  // The residuals with the springs (measure_packing's are frictionless), and the sliding contacts.
  const Grains& g = out.grains;
  const ContactNetwork check = contact_network(g, out.box, HertzMindlin(mat), default_skin(g), &out.springs);
  std::vector<double> gfx, gfy, gtq;
  contact_forces_on_grains(check, g.size(), true, gfx, gfy, gtq);
  double fmax = 0.0, tmax = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    fmax = std::max(fmax, std::hypot(gfx[a], gfy[a]));
    tmax = std::max(tmax, std::abs(gtq[a]) / g.radius[a]);
  }
  int at_cap = 0;
  for (std::size_t p = 0; p < check.size(); ++p)
    if (check.touching(p) && std::abs(check.ft[p]) >= (1.0 - 1e-9) * spec.friction * check.fn[p]) ++at_cap;
  const double fbar = out.stats.mean_force;
  out.stats.max_residual = fmax;
  out.stats.max_residual_rel = fbar > 0.0 ? fmax / fbar : 0.0;
  out.stats.max_torque_residual_rel = fbar > 0.0 ? tmax / fbar : 0.0;
  out.stats.sliding_fraction = out.stats.contacts > 0 ? static_cast<double>(at_cap) / out.stats.contacts : 0.0;
  out.stats.wall_seconds = elapsed();
  return out;
}

}  // namespace granwave
