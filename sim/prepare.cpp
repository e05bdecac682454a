#include "sim/prepare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "sim/engine.h"
#include "sim/errors.h"
#include "sim/random.h"
#include "sim/relax.h"

namespace granwave {

namespace {

/// Random sequential addition of non-overlapping discs: the initial gas.
void make_gas(const PackingSpec& spec, const Material& mat, Grains& g, Box& box) {
  Random rng(spec.seed);
  std::vector<double> radii(spec.n_grains);
  for (int a = 0; a < spec.n_grains; ++a) radii[a] = a < spec.n_grains / 2 ? spec.radius_small : spec.radius_large;
  for (int a = spec.n_grains - 1; a > 0; --a) std::swap(radii[a], radii[rng.below(a + 1)]);  // Fisher–Yates
  double area = 0.0;
  for (double r : radii) area += M_PI * r * r;
  const double box_area = area / spec.gas_fraction;
  box.lx = std::sqrt(box_area / spec.aspect);
  box.ly = box.lx * spec.aspect;
  box.periodic_y = true;
  // Grid of cells of side ≥ 2 R_max for the overlap test.
  const double rmax = std::max(spec.radius_small, spec.radius_large);
  const int ncx = std::max(1, static_cast<int>(box.lx / (2 * rmax)));
  const int ncy = std::max(1, static_cast<int>(box.ly / (2 * rmax)));
  std::vector<std::vector<int>> cells(ncx * ncy);
  g = Grains{};
  for (int a = 0; a < spec.n_grains; ++a) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const double x = rng.uniform() * box.lx, y = rng.uniform() * box.ly;
      const int cx = std::min(ncx - 1, static_cast<int>(x / box.lx * ncx));
      const int cy = std::min(ncy - 1, static_cast<int>(y / box.ly * ncy));
      bool ok = true;
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const int c = ((cy + dy + ncy) % ncy) * ncx + (cx + dx + ncx) % ncx;
          for (int b : cells[c]) {
            const double ddx = box.dx(x, g.x[b]), ddy = box.dy(y, g.y[b]);
            const double s = radii[a] + g.radius[b];
            if (ddx * ddx + ddy * ddy < s * s) {
              ok = false;
              break;
            }
          }
        }
      if (ok) {
        cells[cy * ncx + cx].push_back(a);
        g.add(x, y, radii[a], mat.density);
        placed = true;
      }
    }
    if (!placed) throw InputError("packing.gas_fraction is too high to place the grains without overlap; lower it");
  }
}

double packing_fraction(const Grains& g, const Box& box) {
  double a = 0.0;
  for (double r : g.radius) a += M_PI * r * r;
  return a / box.area();
}

/// Affine rescaling of positions and box to the packing fraction phi.
void compress_to(Engine& e, double phi) {
  Grains& g = e.grains();
  Box box = e.box();
  const double s = std::sqrt(packing_fraction(g, box) / phi);
  for (std::size_t a = 0; a < g.size(); ++a) {
    g.x[a] *= s;
    g.y[a] *= s;
  }
  box.lx *= s;
  box.ly *= s;
  e.set_box(box);
  e.compute_forces();
}

/// FIRE to get near, then Newton to the final tolerance; tightens FIRE if Newton stalls.
RelaxResult relax_full(Engine& e, double fire_tol, double final_tol, long fire_steps) {
  RelaxResult r;
  double tol = std::max(fire_tol, final_tol);
  for (int attempt = 0; attempt < 6; ++attempt) {
    r = relax_fire(e, tol, fire_steps, 0.05 * e.grains().radius[0]);
    RelaxResult n = relax_newton(e, final_tol, 40);
    n.iterations += r.iterations;
    if (n.converged) return n;
    r = n;
    tol = std::max(final_tol, 0.1 * tol);
  }
  return r;
}

/// Relative precision of a contact force from positions rounded to ε·L (L the box size):
/// δw = 2 ε L over a contact of half overlap w, so δf/f = 1.5 δw/w.
double round_off_floor(const Engine& e) {
  const double fbar = e.mean_contact_force();
  if (fbar <= 0.0) return 0.0;
  const Grains& g = e.grains();
  const double r = g.radius[0];
  // Invert f = (2/3) C_n √R w^{3/2} for the typical half overlap.
  const double w = std::pow(fbar / ((2.0 / 3.0) * e.law().cn() * std::sqrt(r)), 2.0 / 3.0);
  const double L = std::max(e.box().lx, e.box().ly);
  return 1.5 * 2.0 * std::numeric_limits<double>::epsilon() * L / w;
}

}  // namespace

PackingStats measure_packing(const Grains& grains, const Box& box, const Material& material,
                             int rattler_min_contacts, std::vector<std::uint8_t>* rattler_out) {
  Grains g = grains;
  Material m = material;
  m.friction = 0.0;
  EngineOptions opt;
  opt.friction = false;
  opt.dt = 1.0;  // no dynamics here
  Engine e(g, box, m, opt);
  const auto& nl = e.neighbors();
  const auto& pf = e.pair_forces();
  const int n = static_cast<int>(g.size());
  std::vector<std::uint8_t> rattler(n, 0);
  // Iteratively remove grains with too few force-bearing contacts among the remaining ones.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> deg(n, 0);
    for (std::size_t p = 0; p < nl.size(); ++p) {
      if (pf.fn[p] <= 0.0) continue;
      const int a = nl.i[p], b = nl.j[p];
      if (rattler[a] || rattler[b]) continue;
      ++deg[a];
      ++deg[b];
    }
    for (int a = 0; a < n; ++a)
      if (!g.is_wall[a] && !rattler[a] && deg[a] < rattler_min_contacts) {
        rattler[a] = 1;
        changed = true;
      }
  }
  PackingStats s;
  long ends = 0, ends_all = 0;
  int mobile = 0, kept = 0;
  std::vector<int> deg_all(n, 0), deg(n, 0);
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (pf.fn[p] <= 0.0) continue;
    ++s.contacts;
    const int a = nl.i[p], b = nl.j[p];
    ++deg_all[a];
    ++deg_all[b];
    if (!rattler[a] && !rattler[b]) {
      ++deg[a];
      ++deg[b];
    }
  }
  for (int a = 0; a < n; ++a) {
    if (g.is_wall[a]) continue;
    ++mobile;
    ends_all += deg_all[a];
    if (rattler[a]) {
      ++s.rattlers;
      continue;
    }
    ++kept;
    ends += deg[a];
  }
  s.phi = packing_fraction(g, box);
  s.z = kept ? static_cast<double>(ends) / kept : 0.0;
  s.z_all = mobile ? static_cast<double>(ends_all) / mobile : 0.0;
  s.pressure = e.pressure();
  s.mean_force = e.mean_contact_force();
  s.max_residual = e.max_residual_force();
  s.max_residual_rel = s.mean_force > 0.0 ? s.max_residual / s.mean_force : 0.0;
  if (rattler_out) *rattler_out = rattler;
  return s;
}

void tile_packing(Grains& g, Box& box, int tx, int ty) {
  if (tx <= 1 && ty <= 1) return;
  const Grains cell = g;
  g = Grains{};
  for (int j = 0; j < ty; ++j)
    for (int i = 0; i < tx; ++i)
      for (std::size_t a = 0; a < cell.size(); ++a) {
        g.add(cell.x[a] + i * box.lx, cell.y[a] + j * box.ly, cell.radius[a], 0.0, cell.is_wall[a]);
        g.mass.back() = cell.mass[a];
        g.inertia.back() = cell.inertia[a];
      }
  box.lx *= tx;
  box.ly *= ty;
}

int freeze_walls(Grains& g, Box& box, double thickness) {
  int count = 0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    const double y = box.wrap_y(g.y[a]);
    g.y[a] = y;
    // A grain at y ≥ thickness ≥ 2 R_max reaches only y ≥ 0, so no interior grain touched a
    // grain across the periodic seam: freezing the layers changes no interior force.
    if (y < thickness || y >= box.ly - thickness) {
      g.is_wall[a] = 1;
      ++count;
    }
  }
  box.periodic_y = false;
  return count;
}

Packing prepare_packing(const PackingSpec& spec, const Material& material, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](const std::string& stage, double frac, const std::string& status) {
    if (progress) progress(stage, frac, status);
  };
  Packing out;
  Material mat = material;
  mat.friction = 0.0;  // frictionless preparation (paper)
  make_gas(spec, mat, out.grains, out.box);
  report("gas", 1.0, "placed " + std::to_string(spec.n_grains) + " grains");

  EngineOptions opt;
  opt.friction = false;
  Engine e(out.grains, out.box, mat, opt);
  const double d_mean = spec.radius_small + spec.radius_large;
  const double f_scale = spec.pressure * d_mean / std::sqrt(3.0);  // triangular-lattice ⟨f⟩ [N]
  const double fire_tol = 1e-3 * f_scale;
  const long fire_steps = 50000;

  double phi = spec.start_fraction;
  double phi_unjammed = -1.0;
  std::vector<std::pair<double, double>> jammed;  // (φ, p^{2/3})
  const double target23 = std::pow(spec.pressure, 2.0 / 3.0);
  int outer = 0;
  for (; outer < spec.max_outer_iterations; ++outer) {
    compress_to(e, phi);
    RelaxResult r = relax_fire(e, fire_tol, fire_steps, 0.05 * spec.radius_small);
    double p = e.pressure();
    char line[200];
    if (p < 1e-3 * spec.pressure) {
      std::snprintf(line, sizeof line, "phi=%.5f unjammed (p=%.3g N/m) after %ld FIRE steps", phi, p, r.iterations);
      report("compress", 0.0, line);
      phi_unjammed = phi;
      phi += spec.fraction_step;
      continue;
    }
    // Jammed. Far from the target a moderate relaxation gives p well enough for the servo;
    // near it, relax to the final tolerance (Newton), since the perturbation to come is tiny.
    const double rel_fire = std::abs(p - spec.pressure) / spec.pressure;
    const double tol = std::max(spec.force_tolerance, round_off_floor(e)) * std::max(e.mean_contact_force(), 1e-300);
    if (rel_fire < 0.05) {
      r = relax_full(e, fire_tol, tol, fire_steps);
    } else {
      RelaxResult n = relax_newton(e, 1e-6 * e.mean_contact_force(), 30);
      n.iterations += r.iterations;
      r = n;
    }
    p = e.pressure();
    if (p < 1e-3 * spec.pressure) {  // it unjammed while relaxing further
      phi_unjammed = phi;
      phi += spec.fraction_step;
      continue;
    }
    const double rel = std::abs(p - spec.pressure) / spec.pressure;
    std::snprintf(line, sizeof line, "phi=%.6f p=%.6g N/m (|dp|/p=%.2e) residual=%.2e <f>, %ld iterations, %.1f s", phi, p, rel,
                  e.max_residual_force() / e.mean_contact_force(), r.iterations,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    report("servo", std::clamp(std::log10(std::max(rel, 1e-300)) / std::log10(spec.pressure_tolerance), 0.0, 1.0), line);
    // Positions are stored to ε·L, so a contact force is known to ~1.5·(ε L / w)·f: at low
    // pressure (w small) that floor exceeds 1e-10 <f>. Accept the floor, and say so.
    const double floor = round_off_floor(e);
    const bool force_ok = e.max_residual_force() <= std::max(spec.force_tolerance, floor) * e.mean_contact_force();
    if (force_ok && spec.force_tolerance < floor && rel < spec.pressure_tolerance) {
      char warn[200];
      std::snprintf(warn, sizeof warn, "force tolerance %.1e <f> is below the round-off floor %.1e <f> at this pressure; "
                    "stopped at %.2e <f>", spec.force_tolerance, floor, e.max_residual_force() / e.mean_contact_force());
      report("servo", 1.0, warn);
    }
    if (rel < spec.pressure_tolerance && force_ok) break;
    jammed.emplace_back(phi, std::pow(p, 2.0 / 3.0));
    double next;
    if (jammed.size() >= 2) {
      const auto [p1, q1] = jammed[jammed.size() - 2];
      const auto [p2, q2] = jammed[jammed.size() - 1];
      next = (q2 != q1) ? p2 + (target23 - q2) * (p2 - p1) / (q2 - q1) : p2 + 1e-4;
    } else {
      const double phi_j = phi_unjammed > 0.0 ? phi_unjammed : phi - 0.02;
      const double slope = jammed[0].second / std::max(phi - phi_j, 1e-6);
      next = phi + (target23 - jammed[0].second) / slope;
    }
    const double max_dphi = 0.02;
    phi = std::clamp(next, phi - max_dphi, phi + max_dphi);
    if (phi <= 0.0) phi = 0.5 * jammed.back().first;
  }
  if (outer >= spec.max_outer_iterations)
    throw NumericalError("preparation did not reach the target pressure within packing.max_outer_iterations");
  out.box = e.box();
  // The pressure of the periodic cell (tiling keeps it): freezing the walls drops the wall–wall
  // contacts from the pair list, which would bias the virial, while every interior force stays.
  const double cell_pressure = e.pressure();
  tile_packing(out.grains, out.box, spec.tile_x, spec.tile_y);
  if (spec.walls) {
    const double t = spec.wall_thickness > 0.0 ? spec.wall_thickness : 2.0 * std::max(spec.radius_small, spec.radius_large);
    freeze_walls(out.grains, out.box, t);
  }
  // Everything else of the packing as it is saved and run: the same contacts, ⟨f⟩ and rattlers
  // as /contacts in packing.h5 and as `run` measures.
  out.stats = measure_packing(out.grains, out.box, material, spec.rattler_min_contacts, &out.rattler);
  out.stats.pressure = cell_pressure;
  out.stats.outer_iterations = outer + 1;
  out.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granwave
