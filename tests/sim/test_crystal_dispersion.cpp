// The dispersion of a triangular crystal under pressure against its closed form
// (tests/sim/crystal_dispersion.h): the closed form's own limits, then ω(k) measured on a crystal
// periodic in x and y, run by the response engine with friction (normal and tangential springs,
// rotations) and read through the wave-field binner.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/dispersion.h"
#include "probes/wave_field.h"
#include "sim/response.h"
#include "tests/sim/crystal_dispersion.h"
#include "tests/sim/sim_test_util.h"

using namespace granwave;

namespace {

constexpr double kRadius = 0.1e-3;  // [m]
constexpr double kStrain = 1e-2;    // overlap 2r − a over the diameter [1]
constexpr double kSpacing = 2 * kRadius * (1 - kStrain);  // a [m]

/// The lattice's contacts from the Hertz–Mindlin law at its overlap: the closed form's input.
test::TriangularLattice lattice(double bond_angle) {
  const HertzMindlin law(test::glass());
  const double w = half_overlap(kSpacing, kRadius, kRadius), reff = effective_radius(kRadius, kRadius);  // [m]
  test::TriangularLattice c;
  c.a = kSpacing;
  c.kn = law.normal_stiffness_r(w, reff);
  c.kt = law.tangential_stiffness(w, reff);
  c.f = law.normal_force(w, reff);
  c.mass = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3) * test::glass().density;
  c.inertia = 0.4 * c.mass * kRadius * kRadius;
  c.bond_angle = bond_angle;
  return c;
}

}  // namespace

// Reference: the triangular lattice of central springs (Ashcroft & Mermin's construction for a
// Bravais lattice with nearest-neighbour springs), whose two branches along a bond (k ∥ x) are
//   m ω_L² = 2k(1 − cos ka) + k(1 − cos ka/2),   m ω_T² = 3k(1 − cos ka/2),
// and perpendicular to one (k ∥ y, q = √3 ka/2)
//   m ω_L² = 3k(1 − cos q),                     m ω_T² = k(1 − cos q).
// Without k_t and f the closed form is that lattice (to round-off, 1e-12).
TEST(CrystalDispersion, ClosedFormIsTheSpringLatticeWithoutFrictionOrPressure) {
  test::TriangularLattice c = lattice(0.0);
  c.kt = 0.0;
  c.f = 0.0;
  const double k = c.kn, m = c.mass, a = c.a;
  for (double ka : {0.3, 1.0, 2.0, 3.0}) {
    const test::CrystalBranches along = test::crystal_branches(c, ka / a, 0.0);
    EXPECT_NEAR(along.longitudinal, std::sqrt((2 * k * (1 - std::cos(ka)) + k * (1 - std::cos(ka / 2))) / m),
                1e-12 * along.longitudinal);
    EXPECT_NEAR(along.transverse, std::sqrt(3 * k * (1 - std::cos(ka / 2)) / m), 1e-12 * along.longitudinal);
    const double q = std::sqrt(3.0) * ka / 2;
    const test::CrystalBranches across = test::crystal_branches(c, 0.0, ka / a);
    EXPECT_NEAR(across.longitudinal, std::sqrt(3 * k * (1 - std::cos(q)) / m), 1e-12 * across.longitudinal);
    EXPECT_NEAR(across.transverse, std::sqrt(k * (1 - std::cos(q)) / m), 1e-12 * across.longitudinal);
  }
}

// Reference: the lattice's moduli of tests/sim/test_modes.cpp (the energy of its bonds under a
// uniform symmetric strain), B = √3 k_n / 2, G = √3 (k_n + k_t − f/a) / 4 [N/m], density
// ρ = m / (√3 a² / 2): the longitudinal slope is √((B + G)/ρ). A transverse wave also turns the
// material by half its shear, w = ½ ∂u_y/∂x, which a symmetric strain leaves out: the grains turn
// with it (no slip), but the compressed bonds turn too and release −½ (f/a)(a w)² each, −p w² per
// area with p = √3 f / a the lattice's pressure, so the transverse slope is √((G − p/2)/ρ).
// Isotropic (the same slopes along a bond and across one) and, with the rotations, the
// rotational branch at k = 0 is ω_R = √(12 ℓ² k_t / I) = √(3 k_t a² / I): six contacts each
// slipping by 2ℓθ (ℓ = a/2). At ka = 1e-4 the slopes are within (ka)² ≈ 1e-8 of the limit: 1e-6.
TEST(CrystalDispersion, ClosedFormSlopesAreTheLatticeModuli) {
  for (double angle : {0.0, M_PI / 2}) {
    const test::TriangularLattice c = lattice(angle);
    const double rho = c.mass / (std::sqrt(3.0) / 2 * c.a * c.a);  // [kg/m²]
    const double bulk = std::sqrt(3.0) * c.kn / 2, shear = std::sqrt(3.0) * (c.kn + c.kt - c.f / c.a) / 4;  // [N/m]
    const double pressure = std::sqrt(3.0) * c.f / c.a;  // [N/m]
    const double k = 1e-4 / c.a;  // [rad/m]
    const test::CrystalBranches b = test::crystal_branches(c, k, 0.0);
    const double cl = std::sqrt((bulk + shear) / rho), ct = std::sqrt((shear - pressure / 2) / rho);  // [m/s]
    EXPECT_NEAR(b.longitudinal / k, cl, 1e-6 * cl) << "bond angle " << angle;
    EXPECT_NEAR(b.transverse / k, ct, 1e-6 * ct) << "bond angle " << angle;
    // The prestress's share of the transverse slope is far above that tolerance: the test sees it.
    EXPECT_GT(std::abs(std::sqrt(shear / rho) - ct), 1e-3 * ct);
    const test::CrystalBranches zero = test::crystal_branches(c, 0.0, 0.0);
    EXPECT_NEAR(zero.rotational, std::sqrt(3 * c.kt * c.a * c.a / c.inertia), 1e-12 * zero.rotational);
    EXPECT_LT(zero.longitudinal, 1e-6 * zero.rotational);
    EXPECT_LT(zero.transverse, 1e-6 * zero.rotational);
  }
}

namespace {

/// A triangular crystal periodic in x and y, no walls: `lines` lines of `per_line` grains, the
/// lines along the bonds (along x for bond angle 0, along y for π/2), alternate lines shifted by
/// a/2; an even number of lines, so both periods fit the lattice. Exactly in equilibrium (every
/// grain has its six neighbours at a). The wave-field bins along x: one per grain spacing a along
/// the lines (bonds along x), one per line (bonds along y).
struct PeriodicCrystal {
  Grains g;
  Box box;
  probes::WaveGrid grid;
};

PeriodicCrystal periodic_crystal(bool bonds_along_x, int lines, int per_line) {
  const double a = kSpacing, h = a * std::sqrt(3.0) / 2;  // [m] spacing along and across the lines
  PeriodicCrystal c;
  c.box.periodic_y = true;
  for (int j = 0; j < lines; ++j)
    for (int i = 0; i < per_line; ++i) {
      const double along = (i + 0.5 * (j % 2) + 0.25) * a, across = (j + 0.5) * h;  // [m]
      if (bonds_along_x)
        c.g.add(along, across, kRadius, test::glass().density);
      else
        c.g.add(across, along, kRadius, test::glass().density);
    }
  c.box.lx = bonds_along_x ? per_line * a : lines * h;
  c.box.ly = bonds_along_x ? lines * h : per_line * a;
  // One band over the whole height (the average over y keeps k_y = 0 only); bins of a lattice
  // line's width along x, centred on the lines across x.
  c.grid.lx = c.box.lx;
  c.grid.nx = bonds_along_x ? per_line : lines;
  c.grid.x0 = bonds_along_x ? 0.0 : 0.5 * h;
  c.grid.y0 = 0.5 * c.box.ly;
  c.grid.band = c.box.ly;
  c.grid.iy_min = 0;
  c.grid.ny = 1;
  return c;
}

/// The wave field of the crystal set going by the velocities
///   v_x = V Σ_m cos(k_m x + φ_m),  v_y = V Σ_m cos(k_m x + ψ_m),  k_m = 2π m / L_x,
/// the same on every line (k_y = 0), sampled every `every` steps for `samples` samples, with
/// the undamped response engine (friction on: tangential springs and rotations).
struct CrystalRecord {
  analysis::WaveField field;
  double dt = 0.0;       ///< [s]
  double seconds = 0.0;  ///< wall time of the run [s]
};

CrystalRecord run_crystal(const PeriodicCrystal& c, int modes, double v, int every, int samples) {
  const auto start = std::chrono::steady_clock::now();
  EngineOptions opt;
  opt.friction = true;
  opt.damping = 0.0;
  ResponseEngine engine(c.g, c.box, test::glass(), opt);
  for (std::size_t i = 0; i < c.g.size(); ++i)
    for (int m = 1; m <= modes; ++m) {
      const double phase = 2 * M_PI * m / c.box.lx * c.g.x[i];
      engine.vx[i] += v * std::cos(phase + 0.7 * m);
      engine.vy[i] += v * std::cos(phase + 1.9 * m);
    }
  const probes::WaveFieldBinner binner(c.g, c.grid);
  CrystalRecord rec;
  rec.dt = engine.timestep();
  analysis::WaveField& f = rec.field;
  f.lx = c.grid.lx;
  f.nx = c.grid.nx;
  f.y = {0.0};
  f.count = binner.counts();
  std::vector<double> cell;
  for (int s = 0; s < samples; ++s) {
    engine.step(every);
    binner.bin(engine.ux, engine.uy, engine.vx, engine.vy, cell);
    f.time.push_back(engine.time());
    f.values.insert(f.values.end(), cell.begin(), cell.end());
  }
  rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rec;
}

/// ω(k) of one orientation: the crystal's record and the peaks of its modes m = 1 … modes.
struct MeasuredBranches {
  CrystalRecord rec;
  std::vector<double> k, longitudinal, transverse;  ///< [rad/m], [rad/s]
  double resolution = 0.0;  ///< 2π / T [rad/s]
  double bias = 0.0;        ///< the peak fit's largest relative error on exact sinusoids [1]
  bool resolved = true;     ///< every mode's peak of both branches found
};

/// The worst relative distance of a measured branch from the closed form `lat`, Verlet-shifted to
/// the record's timestep unless `unshifted` [1].
double worst_error(const MeasuredBranches& b, const test::TriangularLattice& lat, bool longitudinal,
                   bool unshifted = false) {
  double worst = 0.0;
  for (std::size_t i = 0; i < b.k.size(); ++i) {
    const test::CrystalBranches exact = test::crystal_branches(lat, b.k[i], 0.0);
    const double w0 = longitudinal ? exact.longitudinal : exact.transverse;  // [rad/s]
    const double w = unshifted ? w0 : test::verlet_frequency(w0, b.rec.dt);
    worst = std::max(worst, std::abs((longitudinal ? b.longitudinal : b.transverse)[i] - w) / w);
  }
  return worst;
}

/// Runs the crystal (bonds along x or along y), excited at 1e-5 ω₀ w in velocity per mode (ω₀ =
/// √(k_n/m), w the half overlap: displacements below 1e-4 w, nonlinear shifts ~ (u/w)² ≪ 1e-3),
/// for a record of `periods` periods of its slowest mode, and measures its branches with
/// analysis::measure_dispersion (Hann window, zero padding 4, log-parabola refinement). The fit's
/// bias is measured on exact standing waves cos(k_m x + φ) cos(ω_m t) sampled the same way.
MeasuredBranches measure_crystal(bool along_x, int modes, double periods) {
  const int lines = 4, per_line = 32, every = 4;
  const PeriodicCrystal c = along_x ? periodic_crystal(true, lines, per_line) : periodic_crystal(false, per_line, lines);
  const test::TriangularLattice lat = lattice(along_x ? 0.0 : M_PI / 2);
  const double w0 = std::sqrt(lat.kn / lat.mass);  // [rad/s]
  const double v = 1e-5 * half_overlap(kSpacing, kRadius, kRadius) * w0;  // [m/s]
  const double slowest = test::crystal_branches(lat, 2 * M_PI / c.box.lx, 0.0).transverse;  // [rad/s]
  const double dt = ResponseEngine(c.g, c.box, test::glass(), EngineOptions{}).timestep();  // the engine's own [s]
  const int samples = static_cast<int>(std::ceil(periods * 2 * M_PI / slowest / (every * dt)));
  MeasuredBranches b;
  b.rec = run_crystal(c, modes, v, every, samples);
  const analysis::WaveField& f = b.rec.field;
  analysis::WaveField exact = f;
  exact.values.assign(f.values.size(), 0.0);
  for (int m = 1; m <= modes; ++m) {
    b.k.push_back(2 * M_PI * m / c.box.lx);  // [rad/m]
    const test::CrystalBranches w = test::crystal_branches(lat, b.k.back(), 0.0);
    for (std::size_t t = 0; t < f.time.size(); ++t)
      for (int i = 0; i < f.nx; ++i) {
        const double x = 2 * M_PI * m * i / f.nx;
        exact.values[(t * f.nx + i) * 4 + probes::wave_vx] += std::cos(x + 0.7 * m) * std::cos(w.longitudinal * f.time[t]);
        exact.values[(t * f.nx + i) * 4 + probes::wave_vy] += std::cos(x + 1.9 * m) * std::cos(w.transverse * f.time[t]);
      }
  }
  analysis::DispersionOptions options;
  options.max_mode = modes;
  const analysis::Dispersion d = analysis::measure_dispersion(f, options), e = analysis::measure_dispersion(exact, options);
  b.resolution = d.resolution;
  for (int m = 1; m <= modes; ++m) {
    b.resolved = b.resolved && d.longitudinal.points[m - 1].resolved && d.transverse.points[m - 1].resolved;
    b.longitudinal.push_back(d.longitudinal.points[m - 1].omega);
    b.transverse.push_back(d.transverse.points[m - 1].omega);
    const test::CrystalBranches w = test::crystal_branches(lat, b.k[m - 1], 0.0);
    b.bias = std::max({b.bias, std::abs(e.longitudinal.points[m - 1].omega / w.longitudinal - 1),
                       std::abs(e.transverse.points[m - 1].omega / w.transverse - 1)});
  }
  return b;
}

}  // namespace

// Reference: the closed form at the engine's timestep, ω' = (2/dt) asin(ω dt/2) (velocity
// Verlet's map of a harmonic mode; the shift (ω dt)²/24 is 3e-3 at the highest mode here, above
// the tolerance), along a bond (bonds along x) and across one (bonds along y), for the modes
// m = 1 … 12 of 32 bins: k up to 3π/(4w), w the bin width (a along a bond: 56 % of the way to the
// zone corner K; √3 a/2 across one: 75 % of the way to the edge M). The record is 40 periods of
// the slowest mode, so the resolution 2π/T is 1/40 of its frequency; measure_dispersion refines
// the peak below it with a bias ≤ 1.9e-4 × 2π/T (its bound: ≤ 5e-6 of the slowest mode), which
// exact sinusoids of the same record show (printed: 2.5e-6). The measurement agrees to 3e-6, that
// bias; the tolerance 1e-3 is the item's. The closed form without the prestress term −f/a is off by
// 5e-3 in the transverse branch, without the rotations' coupling by 0.3, without the Verlet shift
// by 1.5e-3 to 3e-3 (printed): the test sees each.
TEST(CrystalDispersion, MeasuredBranchesAgreeWithTheClosedForm) {
  test::SingleThread one;
  for (bool along_x : {true, false}) {
    const MeasuredBranches b = measure_crystal(along_x, 12, 40.0);
    const test::TriangularLattice lat = lattice(along_x ? 0.0 : M_PI / 2);
    test::TriangularLattice no_prestress = lat, no_rotation = lat;
    no_prestress.prestress = false;
    no_rotation.rotation = false;
    const char* name = along_x ? "bonds along x (k along a bond)" : "bonds along y (k across a bond)";
    std::printf("%s: %zu samples every %ld steps of dt %.4g s, resolution 2pi/T %.4g rad/s = %.3g of the slowest "
                "mode, peak-fit bias %.2e, run %.2f s\n",
                name, b.rec.field.time.size(), std::lround(b.rec.field.dt() / b.rec.dt), b.rec.dt, b.resolution, b.resolution / b.transverse[0], b.bias,
                b.rec.seconds);
    for (std::size_t i = 0; i < b.k.size(); ++i) {
      const test::CrystalBranches exact = test::crystal_branches(lat, b.k[i], 0.0);
      const double wl = test::verlet_frequency(exact.longitudinal, b.rec.dt);
      const double wt = test::verlet_frequency(exact.transverse, b.rec.dt);
      std::printf("  m %2zu  k %.5g rad/m  L %.8g rad/s (closed form %+.2e)  T %.8g rad/s (%+.2e)\n", i + 1, b.k[i],
                  b.longitudinal[i], b.longitudinal[i] / wl - 1, b.transverse[i], b.transverse[i] / wt - 1);
    }
    const double l = worst_error(b, lat, true), t = worst_error(b, lat, false);
    std::printf("  worst |w - w_closed| / w_closed: L %.2e, T %.2e; without the prestress L %.2e T %.2e; "
                "without the rotations L %.2e T %.2e; without the Verlet shift L %.2e T %.2e\n",
                l, t, worst_error(b, no_prestress, true), worst_error(b, no_prestress, false),
                worst_error(b, no_rotation, true), worst_error(b, no_rotation, false), worst_error(b, lat, true, true),
                worst_error(b, lat, false, true));
    EXPECT_TRUE(b.resolved) << name;
    EXPECT_LT(b.bias, 1e-5) << name;
    EXPECT_LT(l, 1e-3) << name;
    EXPECT_LT(t, 1e-3) << name;
    EXPECT_GT(worst_error(b, no_prestress, false), 1e-3) << name;
    EXPECT_GT(worst_error(b, no_rotation, false), 1e-3) << name;
    EXPECT_GT(worst_error(b, lat, false, true), 1e-3) << name;
  }
}
