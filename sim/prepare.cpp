#include "sim/prepare.h"

#include <algorithm>
#include <numeric>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include "sim/compression.h"
#include "sim/engine.h"
#include "core/errors.h"
#include "sim/frictional_prepare.h"
#include "sim/random.h"
#include "sim/relax.h"
#include "sim/shake_prepare.h"

namespace granwave {

namespace {

/// Random sequential addition of non-overlapping discs: the initial gas.
void make_gas(const PackingSpec& spec, const Material& mat, Grains& g, Box& box) {
  Random rng(spec.seed);
  const std::vector<double> radii = bidisperse_radii(spec, rng);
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

/// A grain held by a single contact cannot be in equilibrium but with that contact open; Newton
/// only shrinks such a force geometrically (w → w/3 per step on f ∝ w^{3/2}), so it stops with
/// the contact barely closed at ~force_tolerance·⟨f⟩, a contact that any perturbation opens.
/// Moves each such grain out of its contact (by the overlap 2w and a few ulps of position);
/// returns how many moved.
int release_single_contacts(Engine& e) {
  Grains& g = e.grains();
  const ContactNetwork& pf = e.network();
  const NeighborList& nl = pf.pairs;
  std::vector<int> deg(g.size(), 0), last(g.size(), -1);
  for (std::size_t q = 0; q < nl.size(); ++q) {
    if (!pf.touching(q)) continue;
    for (int a : {nl.i[q], nl.j[q]}) {
      ++deg[a];
      last[a] = static_cast<int>(q);
    }
  }
  const Box& box = e.box();
  const double ulps = 8.0 * std::numeric_limits<double>::epsilon() * std::max(box.lx, box.ly);  // [m]
  int moved = 0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a] || deg[a] != 1) continue;
    const int q = last[a];
    const int other = nl.i[q] == static_cast<int>(a) ? nl.j[q] : nl.i[q];
    if (deg[other] == 1 && other < static_cast<int>(a)) continue;  // an isolated pair: move one
    const double sign = nl.i[q] == static_cast<int>(a) ? -1.0 : 1.0;  // n points from i to j
    const double step = 2.0 * pf.w[q] + ulps;
    g.x[a] = box.wrap_x(g.x[a] + sign * step * pf.nx[q]);
    g.y[a] = box.wrap_y(g.y[a] + sign * step * pf.ny[q]);
    ++moved;
  }
  if (moved) e.compute_forces();
  return moved;
}

}  // namespace

PackingStats measure_packing(const Grains& g, const Box& box, const Material& material, int rattler_min_contacts,
                             std::vector<std::uint8_t>* rattler_out) {
  Material m = material;
  m.friction = 0.0;
  return measure_packing(g, box, contact_network(g, box, HertzMindlin(m), default_skin(g)), rattler_min_contacts,
                         rattler_out);
}

PackingStats measure_packing(const Grains& g, const Box& box, const ContactNetwork& net, int rattler_min_contacts,
                             std::vector<std::uint8_t>* rattler_out) {
  const NeighborList& nl = net.pairs;
  const int n = static_cast<int>(g.size());
  std::vector<std::uint8_t> rattler(n, 0);
  // Iteratively remove grains with too few force-bearing contacts among the remaining ones.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> deg(n, 0);
    for (std::size_t p = 0; p < nl.size(); ++p) {
      if (!net.touching(p)) continue;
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
    if (!net.touching(p)) continue;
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
  s.pressure = pressure(net, box);
  s.mean_force = mean_contact_force(net);
  std::vector<double> fx, fy, torque;
  contact_forces_on_grains(net, g.size(), false, fx, fy, torque);
  for (int a = 0; a < n; ++a)
    if (!g.is_wall[a]) s.max_residual = std::max(s.max_residual, std::hypot(fx[a], fy[a]));
  s.max_residual_rel = s.mean_force > 0.0 ? s.max_residual / s.mean_force : 0.0;
  if (rattler_out) *rattler_out = rattler;
  return s;
}

double overlap_ratio(double force, double radius, const Material& material) {
  return HertzMindlin(material).half_overlap_at(force, radius) / radius;
}

// Bytes per grain and per neighbour pair of what prepare and run hold at their peak (Grains: 11
// doubles + a flag; pair list and its per-pair forces; ~3 pairs per grain within the skin), and
// per degree of freedom of the sparse LDLT factor of the Newton step / static solve, whose fill-in
// grows like n log n in 2D. Checked against the growth of prepare's peak RSS from N = 2500 to
// 10^4: 2.9 kB per grain measured, 3.5 kB estimated (docs/errors.md).
namespace {
constexpr double kGrainBytes = 11 * sizeof(double) + sizeof(std::uint8_t);
constexpr double kPairBytes = 4 * sizeof(int) + 2 * sizeof(std::int8_t) + 10 * sizeof(double);
constexpr double kPairsPerGrain = 3.0;
constexpr double kFactorBytesPerDofLog = 24.0;
double factor_bytes(double dofs) { return kFactorBytesPerDofLog * dofs * std::log2(std::max(2.0, dofs)); }
}  // namespace

double prepare_memory_bytes(double n) {
  // The packing, the engine's copy in measure_packing and the tiling copy; the pair list with its
  // forces; the stiffness triplets, K and its shifted copy (4 blocks of 2x2 per pair); the factor.
  const double pairs = kPairsPerGrain * n;
  return 3.0 * kGrainBytes * n + 2.0 * kPairBytes * pairs + pairs * 16 * (16.0 + 2 * 12.0) + factor_bytes(2.0 * n);
}

double run_memory_bytes(double n) {
  // The packing, the response engine's reference copy and its 9 response arrays, measure_packing's
  // copy; pairs with 11 reference and response doubles more; the static solve's K (3 DOF) and factor.
  const double pairs = kPairsPerGrain * n;
  return 3.0 * kGrainBytes * n + 9 * sizeof(double) * n + pairs * (2.0 * kPairBytes + 11 * sizeof(double)) +
         pairs * 36 * (16.0 + 12.0) + factor_bytes(3.0 * n);
}

double available_memory_bytes() {
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char key[64];
    double kib = 0.0;
    while (std::fscanf(f, "%63s %lf kB", key, &kib) == 2)
      if (std::string(key) == "MemAvailable:") {
        std::fclose(f);
        return kib * 1024.0;
      }
    std::fclose(f);
  }
  return static_cast<double>(sysconf(_SC_AVPHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

void check_memory(double bytes, const std::string& what) {
  const double avail = available_memory_bytes();
  if (!(avail > 0.0) || bytes <= avail) return;
  const double total = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  const double gib = 1024.0 * 1024.0 * 1024.0;
  char buf[300];
  std::snprintf(buf, sizeof buf, "%s needs ~%.3g GiB, the machine has %.3g GiB available (%.3g GiB total)",
                what.c_str(), bytes / gib, avail / gib, total / gib);
  throw InputError(buf);
}

void check_packing_spec(const PackingSpec& spec, const Material& material) {
  char buf[600];
  // The pair list takes the minimum image: a grain that reaches two periodic images of one
  // neighbour (cell side ≤ 4 R_large) feels only one, is never in equilibrium, and the servo runs
  // all its iterations. The cell is smallest at the densest packing the servo may try (φ ≈ 0.95).
  const double phi_max = 0.95;
  const double r2 = 0.5 * (spec.radius_small * spec.radius_small + spec.radius_large * spec.radius_large);
  const double stretch = std::max(spec.aspect, 1.0 / spec.aspect);
  // The shorter side over R_large, scale-free (tiny radii must not underflow to a zero side).
  const double r2_rel = 0.5 * (std::pow(spec.radius_small / spec.radius_large, 2) + 1.0);
  const double side_rel = std::sqrt(spec.n_grains * M_PI * r2_rel / (phi_max * stretch));
  const double side = side_rel * spec.radius_large;  // [m]
  if (side_rel <= 4.0) {
    const double n_min = std::floor(16.0 * spec.radius_large * spec.radius_large * phi_max * stretch / (M_PI * r2)) + 1;
    if (!(n_min <= 1e8)) {  // no packing.n_grains helps: the aspect is at fault
      std::snprintf(buf, sizeof buf,
                    "key 'packing.aspect': %.3g makes the shorter side of the periodic cell under 4 R_large for any "
                    "packing.n_grains up to 1e8 (it would need n_grains >= %.3g); use an aspect nearer 1",
                    spec.aspect, n_min);
      throw InputError(buf);
    }
    std::snprintf(buf, sizeof buf,
                  "key 'packing.n_grains': %d grains make a periodic cell of side %.3g m at phi = %.2f, not more than "
                  "4 R_large = %.3g m: a grain would touch two periodic images of one neighbour, which the pair list "
                  "(minimum image) cannot represent; use n_grains >= %.0f for these radii and aspect",
                  spec.n_grains, side, phi_max, 4.0 * spec.radius_large, n_min);
    throw InputError(buf);
  }
  if (spec.walls) {
    // The two frozen layers must leave grains between them: with the loosest cell the servo
    // makes (phi ~ 0.8, the tallest box), walls of 2 t or more freeze every grain.
    const double t = spec.wall_thickness > 0.0 ? spec.wall_thickness : 2.0 * spec.radius_large;
    const double height = std::sqrt(spec.n_grains * M_PI * r2 * spec.aspect / 0.8) * spec.tile_y;  // [m]
    if (2.0 * t >= height) {
      std::snprintf(buf, sizeof buf,
                    "key 'packing.wall_thickness': %.3g m at top and bottom freezes every grain of a box ~%.3g m "
                    "high (packing.n_grains, aspect, tile_y); leave mobile grains between the walls: at most ~%.3g m",
                    t, height, 0.25 * height);
      throw InputError(buf);
    }
  }
  const double n_total = static_cast<double>(spec.n_grains) * spec.tile_x * spec.tile_y;
  std::snprintf(buf, sizeof buf, "preparing packing.n_grains x tile_x x tile_y = %.4g grains", n_total);
  check_memory(prepare_memory_bytes(n_total), buf);
  // Overlaps at the target pressure: p = N_c ⟨f⟩ d / (2A) with N_c = Z N / 2 and A = N π⟨R²⟩ / φ
  // gives ⟨f⟩ = 4 p π⟨R²⟩ / (Z φ d); Z = 4 (isostatic) and φ = 0.85 err on the large side
  // (default scene: 0.373 N against the measured 0.345 N).
  const double d_mean = spec.radius_small + spec.radius_large;
  const double f_mean = spec.pressure * M_PI * r2 / (0.85 * d_mean);  // [N]
  const double w_r = overlap_ratio(f_mean, 0.5 * d_mean, material);
  if (w_r > hertz_max_overlap) {
    std::snprintf(buf, sizeof buf,
                  "key 'packing.pressure': %.4g N/m (with material.shear_modulus = %.4g Pa) presses the grains to a "
                  "half overlap w/R ~ %.2g, past %.2g where the run declares itself unstable (and far past %.2g where "
                  "Hertz's law holds); lower it (w/R grows as p^(2/3))",
                  spec.pressure, material.shear_modulus, w_r, hertz_max_overlap, hertz_warn_overlap);
    throw InputError(buf);
  }
  // Positions are stored to ε·L, so a contact force is known to 1.5·2εL/w of itself (see
  // round_off_floor): past 1 % the packing is noise, and the servo would run all its iterations.
  const double l_box = side * stretch * std::max(spec.tile_x, spec.tile_y);  // longest side, from above [m]
  const double force_floor = 3.0 * std::numeric_limits<double>::epsilon() * l_box / (w_r * 0.5 * d_mean);
  if (!(force_floor < 1e-2)) {
    std::snprintf(buf, sizeof buf,
                  "key 'packing.pressure': %.4g N/m (with material.shear_modulus = %.4g Pa) gives half overlaps w/R "
                  "~ %.2g, so small that positions rounded to the box size make each contact force uncertain by %.2g "
                  "of itself (more than 1 %%); raise it",
                  spec.pressure, material.shear_modulus, w_r, force_floor);
    throw InputError(buf);
  }
}

int central_grain(const Grains& g, const Box& box, const std::vector<std::uint8_t>& excluded) {
  int best = -1;
  double best_d = std::numeric_limits<double>::max();
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a] || (a < excluded.size() && excluded[a])) continue;
    const double d = std::hypot(box.dx(0.5 * box.lx, g.x[a]), g.y[a] - 0.5 * box.ly);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(a);
    }
  }
  return best;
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

std::vector<std::size_t> spatial_order(const Grains& g, const Box& box) {
  double rmax = 0.0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  const double h = rmax > 0.0 ? 2.0 * rmax : 1.0;  // [m]
  std::vector<std::size_t> order(g.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto row = [&](std::size_t a) { return static_cast<long>(std::floor(box.wrap_y(g.y[a]) / h)); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const long ra = row(a), rb = row(b);
    return ra != rb ? ra < rb : g.x[a] < g.x[b];
  });
  return order;
}

void keep_phase_record(PackingStats& to, const PackingStats& from) {
  to.gas_seconds = from.gas_seconds;
  to.compress_seconds = from.compress_seconds;
  to.servo_seconds = from.servo_seconds;
  to.newton_seconds = from.newton_seconds;
  to.compress_fire_steps = from.compress_fire_steps;
  to.servo_fire_steps = from.servo_fire_steps;
  to.newton_iterations = from.newton_iterations;
}

namespace {
/// Far from the target: the next φ of the servo from the relaxed state at φ with pressure p [N/m]
/// (the last of `jammed`, the (φ, p) relaxed so far), by one step from the relaxed bulk modulus
/// B = −A dp/dA (dp/dφ = B / φ) and the Hertz scaling p ∝ (φ − φ_J)^{3/2}, which give
/// φ_J = φ − 3 p φ / (2 B) and the φ of the target, φ_J + (φ − φ_J)(p_t / p)^{2/3}. A FIRE
/// relaxation costs thousands of steps, the factorisation for B ~100: measured over seeds 1–4 at
/// N = 2500, 19 % fewer servo FIRE steps at 2e3 N/m and 20 % at 2e1 N/m than the secant through
/// loosely relaxed states, half at N = 1e4 and 2e1 N/m (bench/results/2026-12-22.md). Kept inside the
/// tightest bracket so far (an unjammed or lower-pressure φ below, a higher-pressure one above),
/// else bisected.
double servo_step(const Engine& e, double target, double phi, double p, double phi_unjammed,
                  const std::vector<std::pair<double, double>>& jammed) {
  const double bulk = relaxed_bulk_modulus(e);  // [N/m]
  const double phi_j = bulk > 0.0 ? phi - 1.5 * p * phi / bulk : phi - 0.02;  // else: a guess
  double next = phi_j + (phi - phi_j) * std::pow(target / p, 2.0 / 3.0);
  double lo = phi_unjammed, hi = -1.0;
  for (const auto& [f, q] : jammed) {
    if (q < target && f > lo) lo = f;
    if (q > target && (hi < 0.0 || f < hi)) hi = f;
  }
  if (lo > 0.0 && hi > 0.0 && !(next > lo && next < hi)) next = 0.5 * (lo + hi);
  const double max_dphi = 0.02;
  phi = std::clamp(next, phi - max_dphi, phi + max_dphi);
  if (phi <= 0.0) phi = 0.5 * jammed.back().first;
  return phi;
}

/// The packing as it is saved and run, from the relaxed periodic cell of `e`: tiled, its walls
/// frozen, the grains in spatial order, measured anew (the same contacts, ⟨f⟩ and rattlers as
/// /contacts in packing.h5 and as `run` measures), with the cell's pressure and the phases'
/// record kept.
void finish_packing(Packing& out, const Engine& e, const PackingSpec& spec, const Material& material) {
  out.box = e.box();
  // The pressure of the periodic cell (tiling keeps it): freezing the walls drops the wall–wall
  // contacts from the pair list, which would bias the virial, while every interior force stays.
  const double cell_pressure = e.pressure();
  tile_packing(out.grains, out.box, spec.tile_x, spec.tile_y);
  if (spec.walls) {
    const double rmax = std::max(spec.radius_small, spec.radius_large);  // [m]
    freeze_walls(out.grains, out.box, spec.wall_thickness > 0.0 ? spec.wall_thickness : 2.0 * rmax);
  }
  out.grains.permute(spatial_order(out.grains, out.box));
  const PackingStats phases = out.stats;
  out.stats = measure_packing(out.grains, out.box, material, spec.rattler_min_contacts, &out.rattler);
  keep_phase_record(out.stats, phases);
  out.stats.pressure = cell_pressure;
}
}  // namespace

Packing prepare_packing(const PackingSpec& spec, const Material& material, const ProgressFn& progress) {
  if (spec.friction > 0.0) return prepare_frictional_packing(spec, material, progress);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto lap = clock::now();
  // Adds the time since the last lap to a phase's total [s].
  auto charge = [&lap](double& seconds) {
    const auto now = clock::now();
    seconds += std::chrono::duration<double>(now - lap).count();
    lap = now;
  };
  auto report = [&](const std::string& stage, double frac, const std::string& status) {
    if (progress) progress(stage, frac, status);
  };
  check_packing_spec(spec, material);
  Packing out;
  PackingStats& st = out.stats;
  Material mat = material;
  mat.friction = 0.0;  // frictionless preparation (paper)
  make_gas(spec, mat, out.grains, out.box);
  report("gas", 1.0, "placed " + std::to_string(spec.n_grains) + " grains");

  EngineOptions opt;
  opt.friction = false;
  Engine e(out.grains, out.box, mat, opt);
  charge(st.gas_seconds);
  const double d_mean = spec.radius_small + spec.radius_large;
  const double f_scale = spec.pressure * d_mean / std::sqrt(3.0);  // triangular-lattice ⟨f⟩ [N]
  // Far from the target FIRE only has to give the pressure for the next step in φ (a loose
  // tolerance); near it, it has to bring the packing into the basin of the enthalpy Newton, which
  // then converges quadratically (measured: reliably from 1e-3 f, often not from 1e-2).
  // Tightened (×0.1) whenever the Newton stalls.
  const double servo_tol = 1e-2 * f_scale;
  double fire_tol = 1e-3 * f_scale;
  const long fire_steps = 50000;
  // Within this relative pressure error the enthalpy Newton takes over the servo: further away
  // (a decompression towards jamming opens many contacts) affine steps in φ with FIRE are surer
  // (measured at N = 2500: a band of 2 instead of 0.5 took twice as long).
  const double newton_band = 0.5;

  double phi = spec.protocol == "shake" ? shake_compress(e, spec, f_scale, st, progress) : spec.start_fraction;
  double phi_unjammed = -1.0;
  std::vector<std::pair<double, double>> jammed;  // (φ, p [N/m]) of the jammed states relaxed
  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  int outer = 0;
  bool newton_tried = false;
  for (; outer < spec.max_outer_iterations; ++outer) {
    const bool compressing = jammed.empty() && !newton_tried;
    double& fire_phase = compressing ? st.compress_seconds : st.servo_seconds;
    char line[240];
    compress_to(e, phi);
    RelaxResult r = relax_fire(e, servo_tol, fire_steps, 0.05 * spec.radius_small);
    double p = e.pressure();
    if (p >= 1e-3 * spec.pressure && std::abs(p - spec.pressure) < newton_band * spec.pressure) {
      const long steps = r.iterations;
      r = relax_fire(e, fire_tol, fire_steps, 0.05 * spec.radius_small);
      r.iterations += steps;
      p = e.pressure();
    }
    charge(fire_phase);
    (compressing ? st.compress_fire_steps : st.servo_fire_steps) += static_cast<int>(r.iterations);
    if (p < 1e-3 * spec.pressure) {
      std::snprintf(line, sizeof line, "phi=%.5f unjammed (p=%.3g N/m) after %ld FIRE steps, %.1f s", phi, p,
                    r.iterations, elapsed());
      report("compress", 0.0, line);
      phi_unjammed = phi;
      // While compressing, step up; once a jammed state lies above, bisect towards it.
      double above = -1.0;
      for (const auto& [f, q] : jammed)
        if (f > phi && (above < 0.0 || f < above)) above = f;
      phi = above > 0.0 ? 0.5 * (phi + above) : phi + spec.fraction_step;
      continue;
    }
    double rel = std::abs(p - spec.pressure) / spec.pressure;
    std::snprintf(line, sizeof line, "phi=%.6f p=%.6g N/m (|dp|/p=%.2e) after %ld FIRE steps, %.1f s", phi, p, rel,
                  r.iterations, elapsed());
    report(jammed.empty() ? "compress" : "servo", 0.0, line);
    if (rel < newton_band) {
      // Positions are stored to ε·L, so a contact force is known to ~1.5·(ε L / w)·f: at low
      // pressure (w small) that floor exceeds 1e-10 <f>. Accept the floor, and say so.
      newton_tried = true;
      RelaxResult n;
      long iterations = 0;  // of every pass of this Newton stage (its line's count)
      for (int pass = 0; pass < 4; ++pass) {  // ⟨f⟩ moves with p: re-aim the tolerance
        const double floor = round_off_floor(e);
        const double tol = std::max(spec.force_tolerance, floor) * std::max(e.mean_contact_force(), 1e-300);
        n = relax_enthalpy(e, spec.pressure, tol, spec.pressure_tolerance, 40);
        iterations += n.iterations;
        st.newton_iterations += static_cast<int>(n.iterations);
        if (n.converged && release_single_contacts(e) > 0) continue;  // and balance again
        if (!n.converged || e.max_residual_force() <= std::max(spec.force_tolerance, round_off_floor(e)) *
                                                          e.mean_contact_force())
          break;
      }
      charge(st.newton_seconds);
      p = e.pressure();
      rel = std::abs(p - spec.pressure) / spec.pressure;
      const double floor = round_off_floor(e);
      const double fbar = e.mean_contact_force();
      const bool force_ok = fbar > 0.0 && e.max_residual_force() <= std::max(spec.force_tolerance, floor) * fbar;
      std::snprintf(line, sizeof line, "p=%.6g N/m (|dp|/p=%.2e) residual=%.2e <f> after %ld Newton iterations, %.1f s",
                    p, rel, fbar > 0.0 ? e.max_residual_force() / fbar : 0.0, iterations, elapsed());
      report("newton", std::clamp(std::log10(std::max(rel, 1e-300)) / std::log10(spec.pressure_tolerance), 0.0, 1.0),
             line);
      if (force_ok && rel < spec.pressure_tolerance) {
        if (spec.force_tolerance < floor) {
          char warn[200];
          std::snprintf(warn, sizeof warn, "force tolerance %.1e <f> is below the round-off floor %.1e <f> at this "
                        "pressure; stopped at %.2e <f>", spec.force_tolerance, floor, e.max_residual_force() / fbar);
          report("newton", 1.0, warn);
        }
        break;
      }
      if (p >= 1e-3 * spec.pressure) {
        // The Newton stalled (the contact set keeps changing): relax further with FIRE where
        // it stopped, then try again.
        fire_tol = std::max(1e-6 * f_scale, 0.1 * fire_tol);
        phi = packing_fraction(e.grains(), e.box());
        continue;
      }
      phi_unjammed = packing_fraction(e.grains(), e.box());  // it unjammed on the way down
      phi = phi_unjammed + spec.fraction_step;
      continue;
    }
    jammed.emplace_back(phi, p);
    phi = servo_step(e, spec.pressure, phi, p, phi_unjammed, jammed);
  }
  if (outer >= spec.max_outer_iterations)
    throw NumericalError("preparation did not reach the target pressure within packing.max_outer_iterations");
  finish_packing(out, e, spec, material);
  out.stats.outer_iterations = outer + 1;
  out.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granwave
