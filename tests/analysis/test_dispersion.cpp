// The dispersion analysis (analysis/dispersion.h) on wave fields built from formulas: plane waves
// of known ω(k) and Γ, noise, ensembles, coherent and incoherent fields, decaying amplitudes.
// Every tolerance is derived (or measured, and stated) next to its assertion.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "analysis/dispersion.h"
#include "core/errors.h"

namespace granwave::analysis {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A plane wave a cos(k x − ω t + φ + 0.7 j) e^{−Γ t/2} in one velocity component (2 = vx,
/// 3 = vy), j the band (a phase that differs between bands, as at different depths).
struct Wave {
  double k, omega, gamma, amplitude;
  int component;
  double phase = 0.0;
};

struct Layout {
  int nx = 32;
  double lx = 0.064;                                               // [m]: bins of 2 mm
  std::vector<double> y = {-0.006, -0.004, -0.002, 0.002, 0.004};  // [m]
  int nt = 2048;
  double dt = 5e-6;  // [s]
  double t0 = 0.0;   // [s] first sample
};

/// The field of `waves` plus Gaussian noise of standard deviation `noise` [m/s] in vx and vy of
/// every cell and sample; `extra(x, y, t, c)` adds anything else.
WaveField make_field(const Layout& g, const std::vector<Wave>& waves, double noise = 0.0,
                     unsigned seed = 1,
                     const std::function<double(double, double, double, int)>& extra = nullptr) {
  WaveField f;
  f.lx = g.lx;
  f.nx = g.nx;
  f.y = g.y;
  const std::size_t ny = g.y.size(), nx = static_cast<std::size_t>(g.nx);
  for (int t = 0; t < g.nt; ++t) f.time.push_back(g.t0 + t * g.dt);
  f.count.assign(ny * nx, 3);
  f.values.assign(f.time.size() * ny * nx * 4, 0.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t t = 0; t < f.time.size(); ++t)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double x = i * g.lx / g.nx, time = f.time[t];
        double* v = &f.values[((t * ny + j) * nx + i) * 4];
        v[0] = 1e-6;  // a static displacement, which the velocity analysis never sees
        for (const Wave& w : waves)
          v[w.component] += w.amplitude * std::exp(-0.5 * w.gamma * time) *
                            std::cos(w.k * x - w.omega * time + w.phase + 0.7 * j);
        if (noise > 0.0) v[2] += noise * gauss(rng), v[3] += noise * gauss(rng);
        if (extra)
          for (int c = 0; c < 4; ++c) v[c] += extra(x, g.y[j], time, c);
      }
  return f;
}

double k_of(const Layout& g, int m) { return 2.0 * kPi * m / g.lx; }

// The two laws: a lattice-like cubic correction in vx, the chain's sine law in vy.
constexpr double kC = 100.0, kCt = 60.0, kD = 0.002;  // [m/s], [m/s], [m]
double omega_l(double k) { return kC * k * (1.0 - k * k * kD * kD / 24.0); }
double group_l(double k) { return kC * (1.0 - k * k * kD * kD / 8.0); }
double omega_t(double k) { return 2.0 * kCt / kD * std::sin(0.5 * k * kD); }
double group_t(double k) { return kCt * std::cos(0.5 * k * kD); }

std::vector<Wave> lattice_waves(const Layout& g, double gamma) {
  std::vector<Wave> w;
  for (int m = 1; m <= g.nx / 2; ++m) {
    const double k = k_of(g, m);
    w.push_back({k, omega_l(k), gamma, 1.0 / m, 2, 0.3 * m});
    w.push_back({k, omega_t(k), gamma, 0.5, 3, -0.2 * m});
  }
  return w;
}

// ---- ω(k), Γ and the velocities -----------------------------------------------------------------

TEST(Dispersion, PureToneRefinementBias) {
  // One undamped mode swept over a padded bin (2048 samples padded to 8192: bins of 2π/T / 4).
  // The log-parabola's bias on a Hann main lobe at this spacing is ≤ 1.94e-4 × 2π/T (the bound
  // measure_dispersion computes and reports as the error floor); measured here at most 1.9e-4:
  // tolerance 2.5e-4 × 2π/T. Without the refinement (the bare bin) the error reaches 0.125.
  Layout g;
  g.y = {-0.002};
  const double k = k_of(g, 3), res = 2.0 * kPi / (g.nt * g.dt), bin = res * g.nt / 8192.0;
  double worst = 0.0, floor = 0.0;
  for (int i = 0; i <= 8; ++i) {
    const double omega = 40.0 * res + 0.125 * i * bin;
    const Dispersion d = measure_dispersion(make_field(g, {{k, omega, 0.0, 1.0, 2}}));
    const BranchPoint& p = d.longitudinal.points[2];
    ASSERT_TRUE(p.resolved);
    worst = std::max(worst, std::abs(p.omega - omega) / res);
    floor = p.omega_error / res;
  }
  EXPECT_LT(worst, 2.5e-4) << "largest bias " << worst << " of 2π/T";
  EXPECT_NEAR(floor, 1.94e-4, 0.01e-4);  // one band: no scatter, the error is the bias bound
}

TEST(Dispersion, PlaneWavesFollowTheirBranches) {
  const Layout g;
  const Dispersion d = measure_dispersion(make_field(g, lattice_waves(g, 0.0)));
  const double res = 2.0 * kPi / (g.nt * g.dt);
  EXPECT_NEAR(d.resolution, res, 1e-9 * res);
  EXPECT_NEAR(d.record, g.nt * g.dt, 1e-15);
  EXPECT_EQ(d.bands, 5);
  EXPECT_EQ(d.longitudinal.name, "longitudinal");
  for (const Branch* b : {&d.longitudinal, &d.transverse}) {
    const bool l = b == &d.longitudinal;
    ASSERT_EQ(b->points.size(), 16u);
    EXPECT_EQ(b->last_resolved_mode, 16);
    for (const BranchPoint& p : b->points) {
      SCOPED_TRACE(b->name + " m = " + std::to_string(p.mode));
      const double k = k_of(g, p.mode), omega = l ? omega_l(k) : omega_t(k);
      ASSERT_TRUE(p.resolved);
      EXPECT_NEAR(p.k, k, 1e-9 * k);
      // Travelling waves on exact k bins (no leakage between modes, none between ±ω): the error
      // is the refinement's bias, ≤ 1.94e-4 × 2π/T; tolerance 2.5e-4 × 2π/T (measured 1.9e-4).
      EXPECT_NEAR(p.omega, omega, 2.5e-4 * res);
      EXPECT_LE(std::abs(p.omega - omega), 1.5 * p.omega_error);
      // Undamped: the width is the window's own, removed to ≈ 0 (measured ≤ 0.018 × 2π/T, the
      // residue of the half-power interpolation in quadrature; 0.28 with the window's width
      // measured on a tone on a bin rather than at the peak's offset).
      EXPECT_LT(p.width, 0.03 * res);
      EXPECT_NEAR(p.phase_velocity, omega / k, 1e-9 * omega / k + 2.5e-4 * res / k);
      EXPECT_GT(p.prominence, 1e3);
      if (p.mode == 1 || p.mode == 16) continue;
      // Centred difference over h = k_1: truncation |ω'''| h² / 6 ≤ c d² h² / 24 (both laws), plus
      // the two ω errors over 2h.
      const double c = l ? kC : kCt, h = k_of(g, 1);
      const double tol = c * kD * kD * h * h / 24.0 + 2.0 * 2.5e-4 * res / (2.0 * h);
      EXPECT_NEAR(p.group_velocity, l ? group_l(k) : group_t(k), tol);
    }
    EXPECT_TRUE(std::isnan(b->ioffe_regel));  // Q stays ≫ π
  }
  ASSERT_EQ(d.power_l.k.size(), 17u);
  ASSERT_EQ(d.power_l.omega.size(), 4097u);
  ASSERT_EQ(d.power_l.power.size(), 17u * 4097u);
  // The map's peak power of the travelling mode m = 2 (amplitude 1/2) is a² = 0.25; the Hann
  // lobe sampled within 1/8 of 2π/T of its top loses at most 2.0 % (1 − (sinc δ / (1 − δ²))², δ =
  // 1/8).
  double top = 0.0;
  for (std::size_t n = 0; n < 4097; ++n) top = std::max(top, d.power_l.power[2 * 4097 + n]);
  EXPECT_NEAR(top, 0.25, 0.021 * 0.25);
}

TEST(Dispersion, LineWidthOfDampedModes) {
  // Γ = 8 × 2π/T, ≫ the rectangular window's own 0.89 × 2π/T: the unwindowed peak is the
  // Lorentzian of FWHM Γ; the linear half-power interpolation and the quadrature removal leave
  // ≤ 1 % (measured 0.6 %): tolerance 2 %. (A Hann window would give ≈ Γ/2 here: it weights the
  // record's start, where this mode lives, by t².) Checked where Q = ω/Γ ≥ 8.
  const Layout g;
  const double res = 2.0 * kPi / (g.nt * g.dt), gamma = 8.0 * res;
  const Dispersion d = measure_dispersion(make_field(g, lattice_waves(g, gamma)));
  for (const Branch* b : {&d.longitudinal, &d.transverse})
    for (const BranchPoint& p : b->points) {
      if (p.omega < 8.0 * gamma) continue;
      SCOPED_TRACE(b->name + " m = " + std::to_string(p.mode));
      ASSERT_TRUE(p.resolved);
      EXPECT_NEAR(p.width, gamma, 0.02 * gamma);
      EXPECT_NEAR(p.q, p.omega / p.width, 1e-12 * p.q);
      EXPECT_NEAR(p.attenuation_length, 2.0 * p.group_velocity / p.width,
                  1e-9 * std::abs(p.attenuation_length));
      const double omega = b == &d.longitudinal ? omega_l(p.k) : omega_t(p.k);
      EXPECT_NEAR(p.omega, omega, 5e-4 * res);  // a symmetric peak: measured ≤ 7e-5 × 2π/T
    }
}

TEST(Dispersion, LongWavelengthSpeedAndCutoff) {
  // ω² = c² k² + ω₀² in vx, c = 100 m/s, ω₀ = 3·10⁴ rad/s; the fit takes m ≤ nx/16 = 2
  // (k ≤ π / (8 w)) and at least the first three modes: m ≤ 3. The points are good to 2.5e-4 × 2π/T, so c and ω₀ come out to ~1e-5
  // (measured 6e-6 ± 4.5e-6 and −5e-6 ± 3.8e-6): tolerance 3 errors and 1e-4 relative.
  const Layout g;
  const double c = 100.0, cut = 3e4;
  std::vector<Wave> w;
  for (int m = 1; m <= 16; ++m) {
    const double k = k_of(g, m);
    w.push_back({k, std::sqrt(c * c * k * k + cut * cut), 0.0, 1.0, 2});
  }
  const LongWavelength lw = measure_dispersion(make_field(g, w)).longitudinal.long_wavelength;
  EXPECT_EQ(lw.points, 3);
  EXPECT_NEAR(lw.speed, c, std::max(3.0 * lw.speed_error, 1e-4 * c));
  EXPECT_NEAR(lw.cutoff, cut, std::max(3.0 * lw.cutoff_error, 1e-4 * cut));
  EXPECT_LT(lw.speed_error, 1e-3 * c);
  EXPECT_GT(lw.speed_error, 0.0);
}

TEST(Dispersion, IoffeRegelWhereQCrossesPi) {
  // ω = c k, Γ = β k² with Q = c / (β k) = π at k* = 5.5 k_1: Q crosses π between m = 5 and 6.
  const Layout g;
  const double k1 = k_of(g, 1), beta = kC / (kPi * 5.5 * k1);
  std::vector<Wave> w;
  for (int m = 1; m <= 16; ++m) w.push_back({m * k1, kC * m * k1, beta * m * m * k1 * k1, 1.0, 2});
  const Branch b = measure_dispersion(make_field(g, w)).longitudinal;
  const BranchPoint &p5 = b.points[4], &p6 = b.points[5];
  ASSERT_GT(p5.q, kPi);
  ASSERT_LE(p6.q, kPi);
  // The branch's own points, linear in ω.
  const double own = p5.omega + (kPi - p5.q) / (p6.q - p5.q) * (p6.omega - p5.omega);
  EXPECT_NEAR(b.ioffe_regel, own, 1e-9 * own);
  // The truth, the same interpolation of the exact (ω, Q); the widths (Γ ≥ 24 × 2π/T here) are
  // good to ~1 % (LineWidthOfDampedModes) and the Lorentzian tails of the broad peaks at −ω
  // shift them a little more (measured 0.6 %): tolerance 2 %.
  const double w5 = 5 * kC * k1, w6 = 6 * kC * k1, q5 = kPi * 5.5 / 5, q6 = kPi * 5.5 / 6;
  const double truth = w5 + (kPi - q5) / (q6 - q5) * (w6 - w5);
  EXPECT_NEAR(b.ioffe_regel, truth, 0.02 * truth);
}

// ---- Noise
// ----------------------------------------------------------------------------------------

TEST(Dispersion, PureNoiseIsNotResolved) {
  // White noise in five bands: the band-averaged folded power is χ² with 20 degrees of freedom
  // per bin (10 at m = nx/2, where the series is real and ±ω are the same), its largest local
  // maximum over ~4000 bins ≈ 2.7 (3.5) × the median (measured ≤ 3.7): below 5, far below the
  // threshold 10. (One band alone, χ² with 4, reaches ~7: the threshold's margin is thin there.)
  const Layout g;
  const Dispersion d = measure_dispersion(make_field(g, {}, 1e-3, 7));
  for (const Branch* b : {&d.longitudinal, &d.transverse}) {
    EXPECT_EQ(b->last_resolved_mode, 0);
    EXPECT_EQ(b->long_wavelength.points, 0);
    EXPECT_TRUE(std::isnan(b->ioffe_regel));
    for (const BranchPoint& p : b->points) {
      EXPECT_FALSE(p.resolved) << b->name << " m = " << p.mode;
      EXPECT_LT(p.prominence, 5.0);
    }
  }
}

TEST(Dispersion, LastResolvedModeStopsAtTheFirstGap) {
  const Layout g;
  std::vector<Wave> w;
  for (int m : {1, 2, 3, 5, 6}) w.push_back({k_of(g, m), omega_l(k_of(g, m)), 0.0, 1.0, 2});
  const Branch b = measure_dispersion(make_field(g, w, 1e-3, 3)).longitudinal;
  EXPECT_EQ(b.last_resolved_mode, 3);
  EXPECT_FALSE(b.points[3].resolved);
  EXPECT_TRUE(b.points[4].resolved);
  EXPECT_TRUE(b.points[5].resolved);
  // m = 1 has only m = 2 beside it: one-sided; m = 3 too (m = 4 unresolved).
  EXPECT_NEAR(b.points[2].group_velocity,
              (b.points[2].omega - b.points[1].omega) / (b.points[2].k - b.points[1].k), 1e-9);
  EXPECT_TRUE(std::isnan(b.points[3].group_velocity));
}

// ---- Ensemble
// ---------------------------------------------------------------------------------------

Dispersion noisy_ensemble(int runs, unsigned seed0) {
  Layout g;
  g.nx = 16;
  g.lx = 0.032;
  g.y = {-0.004, -0.002};
  g.nt = 256;
  std::vector<Wave> w;
  for (int m = 1; m <= 8; ++m) w.push_back({k_of(g, m), omega_l(k_of(g, m)), 0.0, 1.0, 2});
  std::vector<WaveField> fields;
  for (int r = 0; r < runs; ++r) fields.push_back(make_field(g, w, 4.0, seed0 + 17 * r));
  return measure_dispersion(fields);
}

TEST(Dispersion, EnsembleErrorCoversTheTruthAndShrinks) {
  // Strong noise (σ = 4 per cell and sample against waves of amplitude 1) moves each
  // realisation's peaks by ~0.05 × 2π/T, some 300 times the refinement's bias: the ensemble's
  // error is the standard error over the realisations, ∝ 1/√R (measured ratio 0.53).
  const Dispersion small = noisy_ensemble(6, 11), large = noisy_ensemble(24, 1001);
  EXPECT_EQ(small.realizations, 6);
  EXPECT_EQ(large.realizations, 24);
  double var_small = 0.0, var_large = 0.0;
  for (int i = 0; i < 8; ++i) {
    const BranchPoint &s = small.longitudinal.points[i], &l = large.longitudinal.points[i];
    SCOPED_TRACE("m = " + std::to_string(i + 1));
    ASSERT_TRUE(s.resolved);
    ASSERT_TRUE(l.resolved);
    const double truth = omega_l(l.k);
    EXPECT_LT(std::abs(s.omega - truth), 3.0 * s.omega_error);
    EXPECT_LT(std::abs(l.omega - truth), 3.0 * l.omega_error);
    EXPECT_GT(s.omega_error, 10.0 * 1.8e-4 * small.resolution);  // the noise, not the floor
    var_small += s.omega_error * s.omega_error, var_large += l.omega_error * l.omega_error;
  }
  // √(6/24) = 0.5. The squared errors are unbiased variances of the mean with 8 × 5 and 8 × 23
  // degrees of freedom: the ratio of their root sums scatters by ~12 %: 0.38 … 0.66.
  const double ratio = std::sqrt(var_large / var_small);
  EXPECT_GT(ratio, 0.38);
  EXPECT_LT(ratio, 0.66);
}

// ---- Coherent fraction
// ------------------------------------------------------------------------------

Layout small_layout() {
  Layout g;
  g.nx = 16;
  g.lx = 0.032;
  g.y = {-0.004, -0.002, 0.0};
  g.nt = 64;
  return g;
}

TEST(CoherentFraction, IdenticalFieldsAreCoherent) {
  const Layout g = small_layout();
  const WaveField f =
      make_field(g, {{k_of(g, 2), 2e4, 0.0, 1.0, 2}, {k_of(g, 1), 1e4, 0.0, 0.5, 3}}, 0.3, 5);
  const Coherence c = coherent_fraction({f, f, f, f});
  EXPECT_EQ(c.kind, "ensemble");
  EXPECT_EQ(c.realizations, 4);
  ASSERT_EQ(c.fraction.size(), g.y.size() * g.nt);
  for (std::size_t i = 0; i < c.fraction.size(); ++i) {
    EXPECT_NEAR(c.fraction[i], 1.0, 1e-12);
    EXPECT_NEAR(c.error[i], 0.0, 1e-12);
  }
}

/// The rms and the largest |pull| of (F − truth) / error over every band and time.
void expect_calibrated(const Coherence& c, const std::function<double(std::size_t)>& truth) {
  double sum2 = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < c.fraction.size(); ++i) {
    const double pull = (c.fraction[i] - truth(i)) / c.error[i];
    sum2 += pull * pull;
    worst = std::max(worst, std::abs(pull));
  }
  const double rms = std::sqrt(sum2 / c.fraction.size());
  // 192 points: the rms of unit pulls is 1 ± 0.05; the jackknife of a ratio is good to ~20 %
  // (measured rms 0.82 for noise alone, 1.08 with a signal; largest pulls 3.4, 3.7).
  EXPECT_GT(rms, 0.7);
  EXPECT_LT(rms, 1.3);
  EXPECT_LT(worst, 4.5);  // the largest of 192 normal pulls is ~2.9
}

TEST(CoherentFraction, IndependentNoiseIsIncoherent) {
  const Layout g = small_layout();
  const int R = 8;
  std::vector<WaveField> runs;
  for (int r = 0; r < R; ++r) runs.push_back(make_field(g, {}, 1.0, 100 + r));
  const Coherence c = coherent_fraction(runs);
  expect_calibrated(c, [](std::size_t) { return 0.0; });
  // Without the bias correction the fraction would be |mean|² / mean |v|² ≈ 1/R.
  double biased = 0.0;
  const std::size_t cells = g.y.size() * g.nx, nt = g.nt;
  for (std::size_t t = 0; t < nt; ++t) {
    double num = 0.0, den = 0.0;
    for (std::size_t cell = 0; cell < cells; ++cell)
      for (int comp : {2, 3}) {
        double s = 0.0, q = 0.0;
        for (const WaveField& f : runs) {
          const double v = f.values[(t * cells + cell) * 4 + comp];
          s += v, q += v * v;
        }
        num += s * s / (R * R), den += q / R;
      }
    biased += num / den / nt;
  }
  EXPECT_NEAR(biased, 1.0 / R, 0.1 / R);  // measured 0.98 / R
  double mean = 0.0;
  for (double f : c.fraction) mean += f / c.fraction.size();
  EXPECT_LT(std::abs(mean), 0.2 / R);
}

TEST(CoherentFraction, SignalAndNoiseOfKnownVariances) {
  // v = A (cos, sin)(kx − ωt) + noise σ per component: |⟨v⟩|² = A², ⟨|v|²⟩ = A² + 2σ²:
  // F = A² / (A² + 2σ²) = 1/3 for A = 1, σ = 1.
  const Layout g = small_layout();
  std::vector<WaveField> runs;
  const double k = k_of(g, 3), w = 3e4;
  for (int r = 0; r < 12; ++r)
    runs.push_back(
        make_field(g, {{k, w, 0.0, 1.0, 2}, {k, w, 0.0, 1.0, 3, -0.5 * kPi}}, 1.0, 300 + r));
  const Coherence c = coherent_fraction(runs);
  expect_calibrated(c, [](std::size_t) { return 1.0 / 3.0; });
}

TEST(CoherentFraction, OneRealisationPlaneWaveIsCoherentAlongX) {
  const Layout g = small_layout();
  const WaveField f = make_field(g, {{0.0, 2e4, 0.0, 1.0, 3, 0.3}, {0.0, 2e4, 1e3, 0.2, 2, 0.0}});
  const Coherence c = coherent_fraction({f});
  EXPECT_EQ(c.kind, "along x");
  for (std::size_t i = 0; i < c.fraction.size(); ++i) {
    EXPECT_NEAR(c.fraction[i], 1.0, 1e-12);
    EXPECT_EQ(c.error[i], 0.0);
  }
  // A wave of k ≠ 0 along the band averages out: F = 0.
  const Coherence s = coherent_fraction({make_field(g, {{k_of(g, 1), 2e4, 0.0, 1.0, 3}})});
  for (double v : s.fraction) EXPECT_NEAR(v, 0.0, 1e-12);
}

// ---- Depth decay
// -----------------------------------------------------------------------------------

// Realisations of boxes of other heights have other bands: the ensemble is cut to the bands all of
// them have, each band's values kept whole, and a realisation with other bins is left out.
TEST(CoherentFraction, EnsembleIsCutToTheCommonBands) {
  Layout a, b, c;
  a.nt = b.nt = c.nt = 64;
  b.y = {-0.004, -0.002, 0.002, 0.004, 0.006};  // one band lower missing, one higher added
  c.nx = 16;
  const WaveField fa = make_field(a, {}, 1.0, 1), fb = make_field(b, {}, 1.0, 2), fc = make_field(c, {}, 1.0, 3);
  const CommonFields common = common_bands({fa, fb, fc});
  EXPECT_EQ(common.left_out, 1);
  ASSERT_EQ(common.fields.size(), 2u);
  const std::vector<double> shared = {-0.004, -0.002, 0.002, 0.004};
  for (const WaveField& f : common.fields) {
    EXPECT_EQ(f.y, shared);
    ASSERT_EQ(f.values.size(), f.time.size() * shared.size() * 32 * 4);
    ASSERT_EQ(f.count.size(), shared.size() * 32);
  }
  // Band −0.004 m is fa's second band and fb's first: its values move with it.
  const std::size_t per_band = 32 * 4, t = 10;
  for (std::size_t v = 0; v < per_band; ++v) {
    EXPECT_EQ(common.fields[0].values[(t * 4 + 0) * per_band + v], fa.values[(t * 5 + 1) * per_band + v]);
    EXPECT_EQ(common.fields[1].values[(t * 4 + 0) * per_band + v], fb.values[(t * 5 + 0) * per_band + v]);
  }
  EXPECT_NO_THROW(coherent_fraction(common.fields));
}

TEST(DepthDecay, PlaneAndCylindricalLengths) {
  // A Gaussian pulse travelling down at c, its amplitude e^{−d/ℓ} (a row source) or e^{−r/ℓ}/√r
  // (a point source, r the distance from it: below the source r = d). Bands 2 mm apart at
  // 100 m/s put every band's peak on a sample (4 steps of 5 μs per band): ℓ exact to round-off
  // (measured 1e-16); the tolerance is 1 %.
  Layout g = small_layout();
  g.y.clear();
  for (int j = 1; j <= 12; ++j) g.y.push_back(-0.002 * j);
  g.nt = 1000;
  const double ell = 0.01, c = 100.0, width = 1e-4, t0 = 2e-4;
  auto pulse = [&](double r, double t) {
    return std::exp(-0.5 * std::pow((t - t0 - r / c) / width, 2));
  };
  const WaveField plane = make_field(g, {}, 0.0, 1, [&](double, double y, double t, int comp) {
    return comp == 3 ? std::exp(y / ell) * pulse(-y, t) : 0.0;
  });
  const DepthDecay p = depth_decay({plane}, false);
  EXPECT_EQ(p.geometry, "plane");
  ASSERT_EQ(p.depth.size(), 12u);
  EXPECT_NEAR(p.length, ell, 0.01 * ell);
  EXPECT_NEAR(p.amplitude[0], std::exp(-0.2), 1e-3);
  const WaveField point = make_field(g, {}, 0.0, 1, [&](double x, double y, double t, int comp) {
    const double dx = std::min(x, g.lx - x), r = std::hypot(dx, y);
    return comp == 3 ? std::exp(-r / ell) / std::sqrt(r) * pulse(r, t) : 0.0;
  });
  const DepthDecay q = depth_decay({point, point}, true);
  EXPECT_EQ(q.geometry, "cylindrical");
  EXPECT_NEAR(q.length, ell, 0.01 * ell);
  // Read as a plane wave, the same field's 1/√d falls faster: a shorter ℓ.
  EXPECT_LT(depth_decay({point}, false).length, 0.9 * ell);
  // No decay: ℓ = +∞.
  const WaveField flat = make_field(g, {}, 0.0, 1, [&](double, double, double t, int comp) {
    return comp == 3 ? pulse(0.0, t) : 0.0;
  });
  EXPECT_TRUE(std::isinf(depth_decay({flat}, false).length));
}

// ---- Bad input
// --------------------------------------------------------------------------------------

void expect_input_error(const std::function<void()>& f, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one about " << words << ")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(Dispersion, BadInputIsAnInputError) {
  Layout g = small_layout();
  g.nt = 10;
  expect_input_error([&] { measure_dispersion(make_field(g, {})); },
                     "10 time samples, at least 16");
  g = small_layout();
  g.nx = 3;
  expect_input_error([&] { measure_dispersion(make_field(g, {})); }, "3 bins along x, at least 4");
  WaveField f = make_field(small_layout(), {});
  f.time[5] += 1e-7;
  expect_input_error([&] { measure_dispersion(f); }, "not uniform");
  expect_input_error([&] { coherent_fraction({f}); }, "not uniform");
  f = make_field(small_layout(), {});
  f.values.pop_back();
  expect_input_error([&] { measure_dispersion(f); }, "values for");
  expect_input_error([&] { measure_dispersion(std::vector<WaveField>{}); }, "no realisation");
  DispersionOptions o;
  o.max_mode = 9;
  expect_input_error([&] { measure_dispersion(make_field(small_layout(), {}), o); }, "max_mode 9");
  o = {};
  o.min_distance = 1.0;
  expect_input_error([&] { measure_dispersion(make_field(small_layout(), {}), o); }, "no band");
  g = small_layout();
  g.nx = 8;
  expect_input_error(
      [&] {
        coherent_fraction({make_field(small_layout(), {}), make_field(g, {})});
      },
      "another grid");
  expect_input_error([&] { depth_decay({make_field(small_layout(), {})}, false); },
                     "fewer than two bands");
}

}  // namespace
}  // namespace granwave::analysis
