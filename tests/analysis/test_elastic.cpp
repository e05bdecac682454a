// Tests for analysis/elastic: the periodic layer and strip against Flamant and Kelvin, force
// balance, boundary conditions, mode convergence, stability, and the paper's geometry widths.
#include "analysis/elastic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/static_profile.h"
#include "analysis/summary.h"
#include "core/errors.h"

namespace granwave::analysis::elastic {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Kind = ElasticProblem::Kind;
using Walls = ElasticProblem::Walls;

ElasticProblem make(Kind kind, Walls walls, double height, double width, double s = 0.5) {
  ElasticProblem p;
  p.kind = kind;
  p.walls = walls;
  p.height = height;
  p.width = width;
  p.load_width = s;
  return p;
}

/// The applied load Q(x): a normalised Gaussian of standard deviation s, periodised.
double load(double x, double s, double width) {
  double q = 0;
  for (int m = -3; m <= 3; ++m) {
    const double y = x + m * width;
    q += std::exp(-0.5 * y * y / (s * s)) / (std::sqrt(2 * kPi) * s);
  }
  return q;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double a : v) m = std::max(m, std::abs(a));
  return m;
}

/// ∫ f(x) dx over the whole line for f ~ 1/x² at infinity, by x = d·tan θ (midpoint rule in θ:
/// the integrand is smooth and vanishes at ±π/2, so the rule converges spectrally).
template <class F>
double line_integral(F f, double d) {
  const int n = 4000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double th = -0.5 * kPi + (i + 0.5) * kPi / n;
    const double c = std::cos(th);
    sum += f(d * std::tan(th)) * d / (c * c);
  }
  return sum * kPi / n;
}

/// Kelvin's FWHM/d from σ_yy ∝ u[(1−2ν) + 2u], u = 1/(1 + (x/d)²): half maximum where
/// 2u² + (1−2ν)u − (3−2ν)/2 = 0.
double kelvin_width_ratio(double nu) {
  const double b = 1 - 2 * nu, c = -(3 - 2 * nu) / 2;
  const double u = (-b + std::sqrt(b * b - 8 * c)) / 4;
  return 2 * std::sqrt(1 / u - 1);
}

const double kFlamantWidth = 2 * std::sqrt(std::sqrt(2.0) - 1);  // ≈ 1.287

// --- (c) closed forms ------------------------------------------------------------------------

// Reference: Flamant's own properties (Johnson, Contact Mechanics §2.2): the line integral of
// σ_yy at any depth equals the applied force, FWHM = 2√(√2−1) d, and σ is divergence free.
TEST(ElasticAnalytic, FlamantCarriesTheForceWithKnownWidth) {
  for (double d : {0.5, 3.0, 40.0}) {
    EXPECT_NEAR(line_integral([&](double x) { return flamant(x, d).yy; }, d), 1.0, 1e-12);
    EXPECT_NEAR(line_integral([&](double x) { return flamant(x, d).xy; }, d), 0.0, 1e-12);
    // Grid step d/1000: linear interpolation of the crossings is accurate to ~1e-7 relative.
    std::vector<double> x, s;
    for (int j = -3000; j <= 3000; ++j) {
      x.push_back(j * d / 1000);
      s.push_back(flamant(x.back(), d).yy);
    }
    EXPECT_NEAR(fwhm(x, s) / d, kFlamantWidth, 1e-6);
  }
  EXPECT_NEAR(kFlamantWidth, 1.2872, 1e-4);
  // Equilibrium ∂xσxx + ∂yσxy = 0, ∂xσxy + ∂yσyy = 0 with y = −d; central differences, step
  // 1e-4 d: truncation ~1e-8 of σ/d, round-off ~1e-12/1e-4 — bound 1e-6 of σ/d.
  const double h = 1e-4;
  for (double x : {-1.3, 0.0, 0.4, 2.5}) {
    const double d = 1.0;
    const double rx = (flamant(x + h, d).xx - flamant(x - h, d).xx) / (2 * h) -
                      (flamant(x, d + h).xy - flamant(x, d - h).xy) / (2 * h);
    const double ry = (flamant(x + h, d).xy - flamant(x - h, d).xy) / (2 * h) -
                      (flamant(x, d + h).yy - flamant(x, d - h).yy) / (2 * h);
    EXPECT_NEAR(rx, 0.0, 1e-6);
    EXPECT_NEAR(ry, 0.0, 1e-6);
  }
}

// Reference: the Kelvin solution's defining properties: equilibrium with the point force (the
// tractions on any circle around it sum to the force), half the force carried by each half-plane,
// antisymmetry of σ_yy about the force, and a divergence-free field away from it.
TEST(ElasticAnalytic, KelvinBalancesThePointForce) {
  for (double nu : {0.0, 0.28, 0.45}) {
    for (double r : {0.3, 5.0}) {
      // ∮ σ·n ds = P = (0, −1) for compression-positive σ (tension-positive tractions give −P).
      const int n = 2000;
      double fx = 0, fy = 0;
      for (int i = 0; i < n; ++i) {
        const double th = 2 * kPi * (i + 0.5) / n;
        const double nx = std::cos(th), ny = std::sin(th);
        const Stress s = kelvin(r * nx, -r * ny, nu);
        fx += (s.xx * nx + s.xy * ny) * r * 2 * kPi / n;
        fy += (s.xy * nx + s.yy * ny) * r * 2 * kPi / n;
      }
      EXPECT_NEAR(fx, 0.0, 1e-12);
      EXPECT_NEAR(fy, -1.0, 1e-12);
    }
    for (double d : {1.0, 7.0}) {
      EXPECT_NEAR(line_integral([&](double x) { return kelvin(x, d, nu).yy; }, d), 0.5, 1e-12);
      EXPECT_NEAR(line_integral([&](double x) { return kelvin(x, -d, nu).yy; }, d), -0.5, 1e-12);
      EXPECT_NEAR(kelvin(0.7, -d, nu).yy, -kelvin(0.7, d, nu).yy, 1e-15);
      EXPECT_NEAR(kelvin(0, d, nu).yy, (3 - 2 * nu) / (4 * kPi * (1 - nu) * d), 1e-15);
    }
    const double h = 1e-4;
    for (double x : {-1.3, 0.4, 2.5})
      for (double d : {-1.0, 1.0}) {
        auto k = [&](double xx, double dd) { return kelvin(xx, dd, nu); };
        const double rx = (k(x + h, d).xx - k(x - h, d).xx) / (2 * h) - (k(x, d + h).xy - k(x, d - h).xy) / (2 * h);
        const double ry = (k(x + h, d).xy - k(x - h, d).xy) / (2 * h) - (k(x, d + h).yy - k(x, d - h).yy) / (2 * h);
        EXPECT_NEAR(rx, 0.0, 1e-6);
        EXPECT_NEAR(ry, 0.0, 1e-6);
      }
  }
}

// --- (a) layer tends to Flamant, (b) strip tends to Kelvin ------------------------------------

/// Largest deviation from a reference over a few points at depths 4 and 8, relative to the
/// reference's peak σ_yy at that depth.
template <class Ref>
double max_relative_error(const ElasticProblem& p, const std::vector<double>& depths, Ref ref) {
  const std::vector<double> xs = {0.0, 1.0, 2.0, 4.0, 8.0, -3.0, -6.0, 12.0};
  const StressProfile r = solve(p, xs, depths);
  double e = 0;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const double peak = std::abs(ref(0.0, depths[i]).yy);
    for (std::size_t j = 0; j < xs.size(); ++j) {
      const Stress f = ref(xs[j], depths[i]);
      const std::size_t k = r.index(i, j);
      e = std::max({e, std::abs(r.sigma_yy[k] - f.yy) / peak, std::abs(r.sigma_xx[k] - f.xx) / peak,
                    std::abs(r.sigma_xy[k] - f.xy) / peak});
    }
  }
  return e;
}

// Reference: Flamant. Sources of difference: the wall at depth H and the periodic images, an
// O(d/H) correction (measured 9.4e-3 and 2.4e-3 of the peak for H = 500 and 2000 at d ≤ 8,
// i.e. ∝ 1/H), and the Gaussian load (relative 2s²/d² = 5e-5 for s = 0.02, d = 4).
// Tolerance: 2× the measured 1/H term at H = 2000; 4× thicker must be at least 3× closer.
TEST(ElasticLayer, TendsToFlamantWhenThick) {
  for (Walls w : {Walls::Rough, Walls::Smooth}) {
    const auto flam = [](double x, double d) { return flamant(x, d); };
    const double e_thin = max_relative_error(make(Kind::Layer, w, 500, 1000, 0.02), {4, 8}, flam);
    const double e_thick = max_relative_error(make(Kind::Layer, w, 2000, 4000, 0.02), {4, 8}, flam);
    EXPECT_LT(e_thick, 5e-3);
    EXPECT_LT(e_thick, e_thin / 3);
  }
  // FWHM → 2√(√2−1) d at d ≪ H, d ≫ s (measured 1.28727 and 1.28721 at d = 4, 8 against
  // 1.28719): the wall shifts the width by ~d/H·1e-2, the load by ~s²/d²; grid step 0.01.
  const ElasticProblem p = make(Kind::Layer, Walls::Rough, 2000, 4000, 0.02);
  const std::vector<double> x = grid(p.width, 0.01);
  const StressProfile r = solve(p, x, {4, 8});
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(fwhm(x, r.row(r.sigma_yy, i)) / r.depth[i], kFlamantWidth, 5e-4);
}

// Reference: Kelvin. The strip's walls and images make an O((d/H)²) correction (measured
// 2.1e-3, 1.3e-4 of the peak for H = 250, 1000 at |d| ≤ 8); the Gaussian adds 2s²/d² = 5e-5.
// Widths: Kelvin's FWHM/d is ν-dependent (1.376 at ν = 0.28; measured 1.37608 at d = 6).
TEST(ElasticStrip, TendsToKelvinWhenLarge) {
  for (Walls w : {Walls::Rough, Walls::Smooth}) {
    ElasticProblem small = make(Kind::Strip, w, 250, 250, 0.02);
    ElasticProblem large = make(Kind::Strip, w, 1000, 1000, 0.02);
    const auto kel = [&](double x, double d) { return kelvin(x, d, small.nu); };
    const double e_small = max_relative_error(small, {4, 8, -4, -8}, kel);
    const double e_large = max_relative_error(large, {4, 8, -4, -8}, kel);
    EXPECT_LT(e_large, 5e-4);
    EXPECT_LT(e_large, e_small / 5);
  }
  for (double nu : {0.1, 0.28, 0.4}) {
    ElasticProblem p = make(Kind::Strip, Walls::Rough, 1000, 1000, 0.02);
    p.nu = nu;
    const std::vector<double> x = grid(p.width, 0.01);
    const StressProfile r = solve(p, x, {6, -6});
    EXPECT_NEAR(fwhm(x, r.row(r.sigma_yy, 0)) / 6, kelvin_width_ratio(nu), 1e-3);
    std::vector<double> above = r.row(r.sigma_yy, 1);
    for (double& v : above) v = -v;  // tension above: the same shape with the opposite sign
    EXPECT_NEAR(fwhm(x, above) / 6, kelvin_width_ratio(nu), 1e-3);
  }
}

// --- force balance ---------------------------------------------------------------------------

/// ∫ σ over one period by the periodic trapezoid rule (the grid's last point repeats the first).
double period_integral(const StressProfile& r, const std::vector<double>& field, std::size_t i) {
  const std::vector<double> row = r.row(field, i);
  double sum = 0;
  for (std::size_t j = 0; j + 1 < row.size(); ++j) sum += row[j];
  return sum * (r.x[1] - r.x[0]);
}

// Reference: statics. A cut below the force carries the share below; for the strip
// (below) − (above) = 1, and the share below is (H − h₀)/H because u_y vanishes at both walls.
// Quadrature: the periodic trapezoid rule integrates every mode n < N exactly, and folded modes
// n ≥ N = L_x/0.1 carry e^{−2π·10·|d|} ≤ e^{−62} at |d| ≥ 1, so only round-off remains (1e-9).
TEST(ElasticForceBalance, CutsCarryTheirShare) {
  for (Walls w : {Walls::Rough, Walls::Smooth}) {
    const ElasticProblem layer = make(Kind::Layer, w, 20, 40);
    const std::vector<double> x = grid(layer.width, 0.1);
    const StressProfile r = solve(layer, x, {1, 5, 13.5, 20});
    for (std::size_t i = 0; i < r.depth.size(); ++i) {
      EXPECT_NEAR(period_integral(r, r.sigma_yy, i), 1.0, 1e-9);
      EXPECT_NEAR(period_integral(r, r.sigma_xy, i), 0.0, 1e-9);
    }
    for (double h0 : {20.0, 12.0}) {
      ElasticProblem strip = make(Kind::Strip, w, 40, 40);
      strip.force_height = h0;
      const StressProfile s = solve(strip, x, {1, 7, h0, -1, -9, -(40 - h0)});
      const double below = (40 - h0) / 40, above = h0 / 40;
      for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(period_integral(s, s.sigma_yy, i), below, 1e-9);
      for (std::size_t i = 3; i < 6; ++i) EXPECT_NEAR(period_integral(s, s.sigma_yy, i), -above, 1e-9);
      EXPECT_NEAR(period_integral(s, s.sigma_yy, 0) - period_integral(s, s.sigma_yy, 3), 1.0, 1e-9);
    }
  }
}

// Reference: local equilibrium ∂xσxx + ∂yσxy = 0, ∂xσxy + ∂yσyy = 0 of the summed series
// (checks that the cos and sin parts and their signs fit together). Central differences with
// step 1e-3 at d ≥ 1: truncation ~1e-6 of the peak stress.
TEST(ElasticForceBalance, SeriesIsInEquilibriumPointwise) {
  const double h = 1e-3;
  for (Kind kind : {Kind::Layer, Kind::Strip}) {
    const ElasticProblem p = make(kind, Walls::Rough, kind == Kind::Layer ? 20 : 40, 40);
    for (double d : {1.5, 10.0, -6.0}) {
      if (kind == Kind::Layer && d < 0) continue;
      for (double x0 : {0.3, 2.0, -7.0}) {
        const StressProfile r = solve(p, {x0 - h, x0, x0 + h}, {d - h, d, d + h});
        auto at = [&](const std::vector<double>& f, int i, int j) { return f[r.index(std::size_t(i), std::size_t(j))]; };
        const double rx = (at(r.sigma_xx, 1, 2) - at(r.sigma_xx, 1, 0)) / (2 * h) -
                          (at(r.sigma_xy, 2, 1) - at(r.sigma_xy, 0, 1)) / (2 * h);
        const double ry = (at(r.sigma_xy, 1, 2) - at(r.sigma_xy, 1, 0)) / (2 * h) -
                          (at(r.sigma_yy, 2, 1) - at(r.sigma_yy, 0, 1)) / (2 * h);
        EXPECT_NEAR(rx, 0.0, 1e-6) << "d=" << d << " x=" << x0;
        EXPECT_NEAR(ry, 0.0, 1e-6) << "d=" << d << " x=" << x0;
      }
    }
  }
}

// --- convergence in the number of modes ------------------------------------------------------

// Reference: the load itself. At the load plane (slowest convergence: no e^{−kd} decay) the
// error of σ_yy(x, 0) against Q(x) must fall with M as the Gaussian's e^{−k_M² s²/2}, and at
// depth 1 successive differences must shrink.
TEST(ElasticModes, ConvergeAsModesGrow) {
  ElasticProblem p = make(Kind::Layer, Walls::Rough, 20, 40);
  const std::vector<double> x = grid(p.width, 0.25);
  double prev_err = 1e300, prev_diff = 1e300;
  std::vector<double> prev;
  for (int m : {8, 16, 32, 64, 128, 256}) {
    p.modes = m;
    const StressProfile r = solve(p, x, {0.0, 1.0});
    double err = 0;
    for (std::size_t j = 0; j < x.size(); ++j)
      err = std::max(err, std::abs(r.sigma_yy[r.index(0, j)] - load(x[j], p.load_width, p.width)));
    // Each mode meets the top condition exactly, so the error is the dropped tail of Q's series.
    double tail = 0;
    for (int n = m + 1; n <= m + 2000; ++n) {
      const double k = 2 * kPi * n / p.width;
      tail += 2 / p.width * std::exp(-0.5 * k * k * p.load_width * p.load_width);
    }
    if (prev_err > 1e-13) {  // until round-off is reached
      EXPECT_LT(err, prev_err);
    }
    EXPECT_LE(err, tail * (1 + 1e-9) + 1e-14);
    const std::vector<double> deep = r.row(r.sigma_yy, 1);
    if (!prev.empty()) {
      double diff = 0;
      for (std::size_t j = 0; j < x.size(); ++j) diff = std::max(diff, std::abs(deep[j] - prev[j]));
      if (prev_diff > 1e-13) {
        EXPECT_LT(diff, prev_diff);
      }
      prev_diff = diff;
    }
    prev = deep;
    prev_err = err;
  }
  EXPECT_LT(prev_err, 1e-12);
  EXPECT_LT(prev_diff, 1e-12);
}

// --- boundary conditions ---------------------------------------------------------------------

// Reference: the boundary conditions themselves. Rough wall: u_x = u_y = 0, hence ε_xx = 0
// along it and, in plane strain, σ_xx = ν/(1−ν) σ_yy there (the paper writes ν σ_yy, the
// plane-stress form). Smooth wall: σ_xy = 0, u_y = 0. Top of the layer: σ_yy = Q, σ_xy = 0.
// Tolerances: round-off of the mode sums, 1e-12 of the field's scale.
TEST(ElasticWalls, LayerConditionsHold) {
  for (Walls w : {Walls::Rough, Walls::Smooth}) {
    const ElasticProblem p = make(Kind::Layer, w, 20, 40);
    const std::vector<double> x = grid(p.width, 0.5);
    const StressProfile r = solve(p, x, {0.0, 10.0, 20.0});
    const double u_scale = max_abs(r.mu_uy), s_scale = max_abs(r.row(r.sigma_yy, 2));
    for (std::size_t j = 0; j < x.size(); ++j) {
      EXPECT_NEAR(r.sigma_yy[r.index(0, j)], load(x[j], p.load_width, p.width), 1e-12);
      EXPECT_NEAR(r.sigma_xy[r.index(0, j)], 0.0, 1e-12);
      EXPECT_NEAR(r.mu_uy[r.index(2, j)], 0.0, 1e-12 * u_scale);
      if (w == Walls::Rough) {
        EXPECT_NEAR(r.mu_ux[r.index(2, j)], 0.0, 1e-12 * u_scale);
        EXPECT_NEAR(r.sigma_xx[r.index(2, j)], p.nu / (1 - p.nu) * r.sigma_yy[r.index(2, j)], 1e-12 * s_scale);
      } else {
        EXPECT_NEAR(r.sigma_xy[r.index(2, j)], 0.0, 1e-12 * s_scale);
      }
    }
    EXPECT_GT(max_abs(r.row(r.mu_ux, 1)), 1e-3 * u_scale);  // the interior does move
  }
}

// Strip: the same wall conditions at both walls; at the force, u and σ_xy continuous,
// σ_yy(0−) − σ_yy(0+) = Q (compression positive) and, since ε_xx is continuous,
// [σ_xx] = ν/(1−ν) [σ_yy]. Just above the force is d = −1e-12 (the fields' gradients are O(1/s²),
// so the offset costs ~1e-12). With the force in the middle: σ_yy, σ_xx antisymmetric and
// σ_xy symmetric about it (mirror y → −y turns the force into its opposite).
TEST(ElasticWalls, StripConditionsHold) {
  for (Walls w : {Walls::Rough, Walls::Smooth})
    for (double h0 : {20.0, 9.0}) {
      ElasticProblem p = make(Kind::Strip, w, 40, 40);
      p.force_height = h0;
      const std::vector<double> x = grid(p.width, 0.5);
      const double top = -(40 - h0);
      const StressProfile r = solve(p, x, {h0, top, 0.0, -1e-12, 5.0, -5.0});
      const double u_scale = max_abs(r.mu_uy), q_scale = max_abs(r.row(r.sigma_yy, 2));
      const double nu = p.nu;
      for (std::size_t j = 0; j < x.size(); ++j) {
        for (std::size_t i : {0, 1}) {
          const double s_scale = max_abs(r.row(r.sigma_yy, i));
          EXPECT_NEAR(r.mu_uy[r.index(i, j)], 0.0, 1e-12 * u_scale);
          if (w == Walls::Rough) {
            EXPECT_NEAR(r.mu_ux[r.index(i, j)], 0.0, 1e-12 * u_scale);
            EXPECT_NEAR(r.sigma_xx[r.index(i, j)], nu / (1 - nu) * r.sigma_yy[r.index(i, j)], 1e-11 * s_scale);
          } else {
            EXPECT_NEAR(r.sigma_xy[r.index(i, j)], 0.0, 1e-12 * s_scale);
          }
        }
        const std::size_t lo = r.index(2, j), up = r.index(3, j);
        const double jump = r.sigma_yy[lo] - r.sigma_yy[up];
        EXPECT_NEAR(jump, load(x[j], p.load_width, p.width), 1e-10 * q_scale);
        EXPECT_NEAR(r.sigma_xx[lo] - r.sigma_xx[up], nu / (1 - nu) * jump, 1e-10 * q_scale);
        EXPECT_NEAR(r.sigma_xy[lo], r.sigma_xy[up], 1e-10 * q_scale);
        EXPECT_NEAR(r.mu_ux[lo], r.mu_ux[up], 1e-10 * u_scale);
        EXPECT_NEAR(r.mu_uy[lo], r.mu_uy[up], 1e-10 * u_scale);
        if (h0 == 20.0) {
          const std::size_t b = r.index(4, j), a = r.index(5, j);
          EXPECT_NEAR(r.sigma_yy[a], -r.sigma_yy[b], 1e-13);
          EXPECT_NEAR(r.sigma_xx[a], -r.sigma_xx[b], 1e-13);
          EXPECT_NEAR(r.sigma_xy[a], r.sigma_xy[b], 1e-13);
        }
      }
    }
}

// --- stability and summation -----------------------------------------------------------------

// The decaying-exponential form must stay finite and accurate for k·H far beyond overflow of
// cosh (k_M H = 2π·20000 ≈ 1.3e5): the extra modes only add terms below 1e-16, so the result
// equals the automatic truncation to round-off.
TEST(ElasticStability, LargeModeCountsStayFinite) {
  for (Kind kind : {Kind::Layer, Kind::Strip})
    for (Walls w : {Walls::Rough, Walls::Smooth}) {
      ElasticProblem p = make(kind, w, 80, 80);
      const std::vector<double> x = grid(p.width, 0.5);
      const std::vector<double> d =
          kind == Kind::Layer ? std::vector<double>{0, 1, 40, 80} : std::vector<double>{1, 39, 40, -1, -40};
      const StressProfile ref = solve(p, x, d);
      p.modes = 20000;
      const StressProfile big = solve(p, x, d);
      for (const auto* f : {&big.sigma_xx, &big.sigma_yy, &big.sigma_xy, &big.mu_ux, &big.mu_uy})
        for (double v : *f) ASSERT_TRUE(std::isfinite(v));
      for (std::size_t k = 0; k < big.sigma_yy.size(); ++k) {
        EXPECT_NEAR(big.sigma_yy[k], ref.sigma_yy[k], 1e-12);
        EXPECT_NEAR(big.sigma_xx[k], ref.sigma_xx[k], 1e-12);
        EXPECT_NEAR(big.sigma_xy[k], ref.sigma_xy[k], 1e-12);
      }
    }
  // Thin layer (k·H down to 6e-4): the wall conditions still hold to 1e-12 of the scale.
  const ElasticProblem thin = make(Kind::Layer, Walls::Rough, 1, 10000);
  const StressProfile r = solve(thin, {0.0, 0.3, 5.0}, {0.5, 1.0});
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(r.mu_ux[r.index(1, j)], 0.0, 1e-12 * max_abs(r.mu_uy));
    EXPECT_NEAR(r.mu_uy[r.index(1, j)], 0.0, 1e-12 * max_abs(r.mu_uy));
  }
}

// The FFTW path (uniform grid whose step divides L_x, modes folded past Nyquist) and the direct
// sum (any other points) evaluate the same series: equal to round-off, also with M ≫ N.
TEST(ElasticSummation, FftMatchesDirectSum) {
  ElasticProblem p = make(Kind::Strip, Walls::Rough, 40, 40);
  for (int m : {0, 300}) {
    p.modes = m;
    const std::vector<double> x = grid(p.width, 0.5);  // N = 80 < 2M for M = 300
    std::vector<double> scattered(x.begin(), x.end());
    scattered.erase(scattered.begin() + 3);  // no longer uniform → direct sum
    const std::vector<double> d = {0.0, 1.0, -2.5, 19.0};
    const StressProfile a = solve(p, x, d), b = solve(p, scattered, d);
    for (std::size_t i = 0; i < d.size(); ++i)
      for (std::size_t j = 0; j < scattered.size(); ++j) {
        const std::size_t ja = j < 3 ? j : j + 1;
        EXPECT_NEAR(a.sigma_yy[a.index(i, ja)], b.sigma_yy[b.index(i, j)], 1e-12);
        EXPECT_NEAR(a.sigma_xy[a.index(i, ja)], b.sigma_xy[b.index(i, j)], 1e-12);
        EXPECT_NEAR(a.mu_ux[a.index(i, ja)], b.mu_ux[b.index(i, j)], 1e-12);
      }
  }
}

// --- the paper's geometry --------------------------------------------------------------------

// L = 40 l box, force at the centre, ν = 0.28, s = 0.5 l, rough walls: the layer (H = 20,
// L_x = 40) and the strip (H = 40, L_x = 40). Printed for the report; asserted: physics only.
// Paper quotes W = 1.30 d for its elastic solution (not asserted).
TEST(ElasticPaperGeometry, ReportsWidths) {
  const double step = 0.02;  // FWHM interpolation error ~(step/W)² ≪ 1e-3
  const ElasticProblem layer = make(Kind::Layer, Walls::Rough, 20, 40);
  const ElasticProblem strip = make(Kind::Strip, Walls::Rough, 40, 40);
  const ElasticProblem smooth_layer = make(Kind::Layer, Walls::Smooth, 20, 40);
  const std::vector<double> x = grid(40, step);
  std::vector<double> d;
  for (int i = 1; i <= 20; ++i) d.push_back(i);
  const StressProfile a = solve(layer, x, d), b = solve(strip, x, d), c = solve(smooth_layer, x, d);
  double sl_wd = 0, sl_dd = 0, ss_wd = 0, ss_dd = 0;
  std::printf("  d   W/d layer rough   W/d strip rough   W/d layer smooth\n");
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double wa = fwhm(x, a.row(a.sigma_yy, i)), wb = fwhm(x, b.row(b.sigma_yy, i));
    const double wc = fwhm(x, c.row(c.sigma_yy, i));
    std::printf("  %2.0f  %8.4f          %8.4f          %8.4f\n", d[i], wa / d[i], wb / d[i], wc / d[i]);
    ASSERT_TRUE(std::isfinite(wa) && std::isfinite(wb) && std::isfinite(wc));
    if (d[i] >= 2) {
      // Elastic spreading is linear, W/d of order one at every depth (a diffusive W ∝ √d would
      // make W/d fall threefold from d = 2 to 20); d = 1 is still set by the load width s.
      EXPECT_GT(wa / d[i], 1.0);
      EXPECT_LT(wa / d[i], 1.6);
      // The strip spreads more than the layer: the material above the force also carries load
      // and the Kelvin width (1.376 d at ν = 0.28) exceeds Flamant's (1.287 d).
      EXPECT_GT(wb, wa);
      sl_wd += wa * d[i];
      sl_dd += d[i] * d[i];
      ss_wd += wb * d[i];
      ss_dd += d[i] * d[i];
    }
  }
  const double slope_layer = sl_wd / sl_dd, slope_strip = ss_wd / ss_dd;
  std::printf("  least-squares W = a d over d = 2..20: layer a = %.4f, strip a = %.4f\n", slope_layer,
              slope_strip);
  RecordProperty("layer_width_slope", std::to_string(slope_layer));
  RecordProperty("strip_width_slope", std::to_string(slope_strip));
  // Near the force, far from the wall, each tends to its infinite-body width (Gaussian and
  // wall corrections of a few per cent at d = 6 in a 20 l layer / 40 l strip).
  EXPECT_NEAR(fwhm(x, a.row(a.sigma_yy, 5)) / 6, kFlamantWidth, 0.05 * kFlamantWidth);
  EXPECT_NEAR(fwhm(x, b.row(b.sigma_yy, 5)) / 6, kelvin_width_ratio(0.28), 0.05 * kelvin_width_ratio(0.28));

  // The paper finds the elastic stress insensitive to ν: check the layer's width at mid depth.
  std::printf("  nu-dependence of W/d at d = 10 (layer rough, strip rough):");
  std::vector<double> wl;
  for (double nu : {0.1, 0.28, 0.4}) {
    ElasticProblem pl = layer, ps = strip;
    pl.nu = ps.nu = nu;
    const StressProfile rl = solve(pl, x, {10}), rs = solve(ps, x, {10});
    wl.push_back(fwhm(x, rl.row(rl.sigma_yy, 0)) / 10);
    std::printf("  nu=%.2f: %.4f, %.4f", nu, wl.back(), fwhm(x, rs.row(rs.sigma_yy, 0)) / 10);
  }
  std::printf("\n");
  EXPECT_LT(std::abs(wl[2] - wl[0]), 0.03 * wl[1]);
}

// --- helpers and validation ------------------------------------------------------------------

TEST(ElasticFwhm, InterpolatesTheHalfMaximumCrossings) {
  // A triangle of base 4 peaked on a grid point: linear interpolation is exact, FWHM = 2.
  std::vector<double> x, t;
  for (int j = -30; j <= 30; ++j) {
    x.push_back(0.1 * j + 0.03);
    t.push_back(std::max(0.0, 1 - std::abs(x.back() - 0.03) / 2));
  }
  EXPECT_NEAR(fwhm(x, t), 2.0, 1e-12);
  std::vector<double> flat(x.size(), 1.0);
  EXPECT_TRUE(std::isnan(fwhm(x, flat)));
}

TEST(ElasticProblemCheck, RejectsBadInput) {
  ElasticProblem p;
  EXPECT_NO_THROW(p.validate());
  auto bad = [](auto edit) {
    ElasticProblem q;
    edit(q);
    EXPECT_THROW(q.validate(), InputError);
  };
  bad([](ElasticProblem& q) { q.height = 0; });
  bad([](ElasticProblem& q) { q.width = -1; });
  bad([](ElasticProblem& q) { q.nu = 0.5; });
  bad([](ElasticProblem& q) { q.nu = -1; });
  bad([](ElasticProblem& q) { q.load_width = -0.1; });
  bad([](ElasticProblem& q) { q.modes = -2; });
  bad([](ElasticProblem& q) {
    q.kind = Kind::Strip;
    q.force_height = 25;
  });
  const ElasticProblem layer = make(Kind::Layer, Walls::Rough, 20, 40);
  EXPECT_THROW(solve(layer, {0.0}, {21.0}), InputError);
  EXPECT_THROW(solve(layer, {0.0}, {-1.0}), InputError);
  EXPECT_NO_THROW(solve(make(Kind::Strip, Walls::Rough, 40, 40), {0.0}, {-20.0, 20.0}));
  EXPECT_THROW(solve(make(Kind::Layer, Walls::Rough, 20, 40, 0.0), {0.0}, {0.0, 1.0}), InputError);  // diverges
}

// Reference: a point force (load width 0) on a layer much deeper and wider than the depth is
// Flamant's half-plane, σ_yy = (2/π)(f/d)(1 + (x/d)²)^−2 (Johnson, Contact Mechanics §2.2); the smooth
// wall and the periodic images make a correction growing as (d/H)³ (measured 4.5e-8, 3.6e-7, 2.8e-6
// of the peak at d = 1, 2, 4). With s = 0 every mode has full weight: only exp(−k d) makes the series converge.
TEST(ElasticLayer, PointForceIsFlamantNearTheSurface) {
  const ElasticProblem p = make(Kind::Layer, Walls::Smooth, 200, 400, 0.0);
  const std::vector<double> x = {0.0, 0.5, 1.0, 2.0, 4.0}, d = {1.0, 2.0, 4.0};
  const StressProfile r = solve(p, x, d);
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double ref = flamant(x[j], d[i]).yy;
      EXPECT_NEAR(r.sigma_yy[r.index(i, j)], ref, 1e-5 * flamant(0.0, d[i]).yy) << "x " << x[j] << " d " << d[i];
    }
}

// Reference: the Kelvin field of a downward point force, mirrored about the force: σ_xx and σ_yy
// are odd in y (compression below, the same dilatation above), σ_xy even. The symmetry measure
// is 0 for it with the parities analyze uses, 2 with the wrong ones; the summary.json docs (also in
// report.md) and docs/formats.md state that sign rule: + for xx, yy; − for xy.
TEST(ElasticAnalytic, SymmetryMeasureOfTheKelvinFieldAndItsDocs) {
  using analysis::Parity;
  std::vector<double> bxx, byy, bxy, axx, ayy, axy;
  for (int i = -30; i <= 30; ++i) {
    const double x = 0.5 * i;
    const Stress b = kelvin(x, 4.0, 0.28), a = kelvin(x, -4.0, 0.28);  // y = −4 (below), +4 (above)
    bxx.push_back(b.xx), byy.push_back(b.yy), bxy.push_back(b.xy);
    axx.push_back(a.xx), ayy.push_back(a.yy), axy.push_back(a.xy);
  }
  EXPECT_NEAR(analysis::symmetry(bxx, axx, Parity::odd), 0.0, 1e-12);
  EXPECT_NEAR(analysis::symmetry(byy, ayy, Parity::odd), 0.0, 1e-12);
  EXPECT_NEAR(analysis::symmetry(bxy, axy, Parity::even), 0.0, 1e-12);
  EXPECT_NEAR(analysis::symmetry(byy, ayy, Parity::even), 2.0, 1e-12);
  EXPECT_NEAR(analysis::symmetry(bxy, axy, Parity::odd), 2.0, 1e-12);

  const std::string row =
      "| `statics.symmetry.{xx,yy,xy}`, `mean_*` | 1 | ‖σ(x,−\\|y\\|) ± σ(x,\\|y\\|)‖/‖σ(x,−\\|y\\|)‖ (+ for xx, yy; − for xy): 0 = "
      "mirror image |";
  EXPECT_NE(analysis::summary_docs().find(row), std::string::npos) << "report.md: " << row;
  std::ifstream in(std::string(GRANWAVE_SOURCE_DIR) + "/docs/formats.md");
  std::stringstream formats;
  formats << in.rdbuf();
  EXPECT_NE(formats.str().find(row), std::string::npos) << "docs/formats.md: " << row;
}

}  // namespace
}  // namespace granwave::analysis::elastic
