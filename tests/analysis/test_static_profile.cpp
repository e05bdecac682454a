// Static profile analysis (analysis/static_profile.h): widths, peaks, model fits and comparison,
// width slope and up–down symmetry, against analytic values and synthetic data of known origin.
#include "analysis/profile_fit.h"
#include "analysis/static_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/errors.h"

namespace ga = granwave::analysis;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> grid(double lo, double hi, double step) {
  std::vector<double> x;
  for (int i = 0; lo + i * step <= hi + 1e-12; ++i) x.push_back(lo + i * step);
  return x;
}

std::vector<double> gaussian(const std::vector<double>& x, double mean, double s, double area) {
  std::vector<double> v;
  for (double xi : x) {
    v.push_back(area / (std::sqrt(2 * kPi) * s) * std::exp(-(xi - mean) * (xi - mean) / (2 * s * s)));
  }
  return v;
}

/// A profile with Gaussian noise of standard deviation `noise` and that as its stated error.
ga::Profile noisy(double y, const std::vector<double>& x, std::vector<double> v, double noise,
                  std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  for (double& vi : v) vi += n(rng);
  ga::Profile p;
  p.y = y;
  p.x = x;
  p.value = std::move(v);
  p.error.assign(x.size(), noise);
  return p;
}

/// |fitted − true| within k standard errors.
void expect_within(const ga::FitResult& r, const char* name, double truth, double k) {
  EXPECT_NEAR(r.param(name), truth, k * r.error(name)) << ga::to_string(r.model) << " " << name
                                                       << " ± " << r.error(name);
}

/// χ²/dof of a correct model with the right errors is 1 ± √(2/dof); allow ~4 of those.
void expect_good_chi2(const ga::FitResult& r) {
  const double band = 4.0 * std::sqrt(2.0 / r.dof);
  EXPECT_NEAR(r.reduced_chi2, 1.0, band) << ga::to_string(r.model);
  EXPECT_TRUE(r.converged) << ga::to_string(r.model);
}

}  // namespace

// Reference: the Flamant half-plane profile (2/π)(1/y)(1 + (x/y)²)⁻² reaches half its maximum at
// x/y = ±√(√2 − 1), so FWHM = 2√(√2 − 1) y = 1.2872 y (paper's elastic width scale). Sampled at
// the cell centres x = 0, ±1, ... with the peak on a sample; linear interpolation of a crossing
// errs by at most h²/8·|v''|/|v'| at the crossing, computed here; tolerance is twice that bound
// for the two sides.
TEST(StaticProfile, FwhmOfFlamantProfile) {
  for (double y : {4.0, 10.0}) {
    const auto x = grid(-40, 40, 1.0);
    const auto v = ga::flamant_profile(x, -y, 1.0);
    const double u = std::sqrt(std::sqrt(2.0) - 1.0), q = 1 + u * u;
    const double d1 = 4 * u / std::pow(q, 3) / y;                              // |v'|·(π y/2)
    const double d2 = std::abs(-4 / std::pow(q, 3) + 24 * u * u / std::pow(q, 4)) / (y * y);
    const double bound = 1.0 / 8.0 * d2 / d1;
    const auto w = ga::fwhm(x, v);
    ASSERT_TRUE(w.bounded);
    EXPECT_NEAR(w.width, 2 * u * y, 2 * bound) << "y = " << y;
    if (y >= 10) {
      EXPECT_NEAR(w.width / y, 1.2872, 0.005);  // 2·bound/y = 0.003 here
    }
    EXPECT_NEAR(w.left, -w.right, 1e-12);
    EXPECT_EQ(w.peak_x, 0.0);
  }
}

// Reference: FWHM of a Gaussian = 2√(2 ln 2) s. Same interpolation bound, |v''/v'| = |x²/s² − 1|/x
// at x = 1.1774 s.
TEST(StaticProfile, FwhmOfGaussian) {
  const double s = 3.0, h = 0.25;
  const auto x = grid(-20, 20, h);
  const auto w = ga::fwhm(x, gaussian(x, 0.0, s, 1.0));
  const double xc = std::sqrt(2 * std::log(2.0)) * s;
  const double bound = h * h / 8 * std::abs(xc * xc / (s * s) - 1) / xc;
  ASSERT_TRUE(w.bounded);
  EXPECT_NEAR(w.width, 2 * std::sqrt(2 * std::log(2.0)) * s, 2 * bound);
}

// Documented behaviour: a window that never falls below half on one side gives NaN and
// bounded = false; a non-positive profile too.
TEST(StaticProfile, FwhmFlagsUnboundedPeaks) {
  const auto x = grid(-5, 5, 1.0);
  const auto wide = ga::fwhm(x, gaussian(x, 3.0, 10.0, 1.0));
  EXPECT_FALSE(wide.bounded);
  EXPECT_TRUE(std::isnan(wide.width));
  EXPECT_TRUE(std::isnan(wide.right));
  const std::vector<double> negative(x.size(), -1.0);
  EXPECT_FALSE(ga::fwhm(x, negative).bounded);
  EXPECT_THROW(ga::fwhm({0.0, 0.0}, {1.0, 2.0}), granwave::InputError);
}

// Reference: one Gaussian has one peak; two Gaussians 2 × 5 apart with s = 1.5 have two; merged
// ones (separation < 2s, no dip) have one; ripples of 1% of the maximum are not significant at
// a prominence fraction of 0.1.
TEST(StaticProfile, CountsSingleAndDoublePeaks) {
  const auto x = grid(-20, 20, 0.5);
  EXPECT_EQ(ga::count_peaks(x, gaussian(x, 0.0, 2.0, 1.0), 0.1), 1);
  auto two = gaussian(x, -5.0, 1.5, 0.5);
  const auto right = gaussian(x, 5.0, 1.5, 0.5);
  for (std::size_t i = 0; i < x.size(); ++i) two[i] += right[i];
  const auto peaks = ga::find_peaks(x, two, 0.1);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].x, -5.0, 1e-12);
  EXPECT_NEAR(peaks[1].x, 5.0, 1e-12);
  auto merged = gaussian(x, -1.0, 1.5, 0.5);
  const auto m2 = gaussian(x, 1.0, 1.5, 0.5);
  for (std::size_t i = 0; i < x.size(); ++i) merged[i] += m2[i];
  EXPECT_EQ(ga::count_peaks(x, merged, 0.1), 1);
  auto rippled = gaussian(x, 0.0, 4.0, 1.0);
  const double vmax = rippled[x.size() / 2];
  for (std::size_t i = 0; i < x.size(); ++i) rippled[i] += 0.01 * vmax * std::sin(3.0 * x[i]);
  EXPECT_GT(ga::count_peaks(x, rippled, 0.0), 1);
  EXPECT_EQ(ga::count_peaks(x, rippled, 0.1), 1);
}

// Reference: synthetic data from each model with known parameters and Gaussian noise of known
// σ (fixed seed). A correct fit recovers each parameter within 4 standard errors and gives
// χ²/dof ≈ 1 (see expect_good_chi2).
TEST(StaticProfile, FitsRecoverKnownParameters) {
  std::mt19937_64 rng(20240611u);
  const auto x = grid(-25, 25, 1.0);
  const double noise = 0.002;

  const auto par = noisy(-6.0, x, ga::parabolic_profile(x, -6.0, 0.8, 0.9), noise, rng);
  const auto fp = ga::fit_parabolic(par);
  expect_within(fp, "D", 0.8, 4);
  expect_within(fp, "amplitude", 0.9, 4);
  expect_good_chi2(fp);
  EXPECT_LT(fp.rms, 1.5 * noise);

  // Above the force the response is a dilatation: same fit, negative amplitude.
  const auto dil = noisy(6.0, x, ga::parabolic_profile(x, 6.0, 0.8, -0.9), noise, rng);
  const auto fd = ga::fit_parabolic(dil);
  expect_within(fd, "D", 0.8, 4);
  expect_within(fd, "amplitude", -0.9, 4);
  expect_good_chi2(fd);

  ga::FitOptions fixed;
  fixed.fit_amplitude = false;
  fixed.amplitude = 0.9;
  const auto fpf = ga::fit_parabolic(par, fixed);
  ASSERT_EQ(fpf.n_params, 1);
  expect_within(fpf, "D", 0.8, 4);
  EXPECT_EQ(fpf.amplitude, 0.9);

  const auto hyp = noisy(-8.0, x, ga::hyperbolic_profile(x, -8.0, 0.6, 1.2, 1.0), noise, rng);
  const auto fh = ga::fit_hyperbolic(hyp);
  expect_within(fh, "c", 0.6, 4);
  expect_within(fh, "w", 1.2, 4);
  expect_within(fh, "amplitude", 1.0, 4);
  expect_good_chi2(fh);

  const auto ref = ga::flamant_profile(x, -8.0, 1.0);
  std::vector<double> scaled(ref);
  for (double& v : scaled) v *= 0.95;
  const auto ela = noisy(-8.0, x, scaled, noise, rng);
  const auto fe = ga::fit_elastic(ela, ref);
  expect_within(fe, "amplitude", 0.95, 4);
  expect_good_chi2(fe);
  ga::FitOptions none;
  none.fit_amplitude = false;
  none.amplitude = 0.95;
  const auto fe0 = ga::fit_elastic(ela, ref, none);
  EXPECT_EQ(fe0.n_params, 0);
  EXPECT_EQ(fe0.dof, fe0.n_points);
  expect_good_chi2(fe0);

  // Without stated errors the covariance is scaled by the residual variance: with homoscedastic
  // noise the standard errors match the weighted ones to within the scatter of s² (~25%).
  auto unweighted = par;
  unweighted.error.clear();
  const auto fu = ga::fit_parabolic(unweighted);
  EXPECT_NEAR(fu.param("D"), fp.param("D"), 1e-8);
  EXPECT_NEAR(fu.error("D") / fp.error("D"), 1.0, 0.3);
  EXPECT_NEAR(fu.reduced_chi2, noise * noise, 0.5 * noise * noise);
}

// Joint fits share D (parabolic) or c, w (hyperbolic) across depths; same criterion.
TEST(StaticProfile, JointFitsRecoverSharedParameters) {
  std::mt19937_64 rng(7u);
  const auto x = grid(-25, 25, 1.0);
  const double noise = 0.002;
  std::vector<ga::Profile> par, hyp;
  for (double y : {-2.0, -4.0, -6.0, -8.0, -10.0}) {
    par.push_back(noisy(y, x, ga::parabolic_profile(x, y, 0.8, 1.0), noise, rng));
    hyp.push_back(noisy(y, x, ga::hyperbolic_profile(x, y, 0.5, 1.0, 1.0), noise, rng));
  }
  const auto fp = ga::fit_parabolic_joint(par);
  expect_within(fp, "D", 0.8, 4);
  expect_within(fp, "amplitude", 1.0, 4);
  expect_good_chi2(fp);
  const auto fh = ga::fit_hyperbolic_joint(hyp);
  expect_within(fh, "c", 0.5, 4);
  expect_within(fh, "w", 1.0, 4);
  expect_good_chi2(fh);
}

// Synthetic data from each theory at depths 2…10 l (noise 0.002 f/l, peak values 0.03–0.2):
// compare_theories must name the generating model at every depth and jointly. Elastic data are
// Flamant profiles, the reference handed to the elastic fit. At a single depth a Gaussian is the
// c = 0 limit of the hyperbolic family, so on parabolic data the two reach the same χ² and the
// parabolic wins through its smaller parameter count (χ²/dof 1.101 vs 1.124 at y = −2 with this
// seed); the joint comparison, where width ∝ √y and constant-width twin peaks differ, is the
// discriminating one (χ²/dof 0.89 vs 10.5).
TEST(StaticProfile, CompareTheoriesPicksTheGeneratingModel) {
  std::mt19937_64 rng(99u);
  const auto x = grid(-25, 25, 1.0);
  const double noise = 0.002;
  const std::vector<double> ys{-2.0, -4.0, -6.0, -8.0, -10.0};
  std::vector<std::vector<double>> refs;
  for (double y : ys) refs.push_back(ga::flamant_profile(x, y, 1.0));
  for (ga::Model truth : {ga::Model::parabolic, ga::Model::hyperbolic, ga::Model::elastic}) {
    std::vector<ga::Profile> data;
    for (std::size_t k = 0; k < ys.size(); ++k) {
      const double y = ys[k];
      std::vector<double> v = truth == ga::Model::parabolic  ? ga::parabolic_profile(x, y, 0.8, 1.0)
                              : truth == ga::Model::hyperbolic ? ga::hyperbolic_profile(x, y, 0.5, 1.0, 1.0)
                                                               : refs[k];
      data.push_back(noisy(y, x, v, noise, rng));
    }
    const auto cmp = ga::compare_theories(data, refs);
    ASSERT_TRUE(cmp.has_elastic);
    EXPECT_EQ(cmp.best, truth) << "joint, truth " << ga::to_string(truth) << ", got "
                               << ga::to_string(cmp.best);
    for (const auto& h : cmp.heights) {
      EXPECT_EQ(h.best, truth) << "y = " << h.y << ", truth " << ga::to_string(truth)
                               << ": parabolic " << h.parabolic.reduced_chi2 << ", hyperbolic "
                               << h.hyperbolic.reduced_chi2 << ", elastic "
                               << h.elastic.reduced_chi2;
    }
  }
}

// Reference: exact lines and a hand-computed 3-point case (y = 1, 2, 3; W = 1, 3, 2):
// through the origin k = 13/14, RSS = 27/14, se(k) = √(RSS/2/14); with intercept slope 1/2, intercept 1,
// s² = 1.5, se(slope) = √(1.5/2), se(intercept) = √(1.5 (1/3 + 4/2)).
TEST(StaticProfile, WidthSlope) {
  const std::vector<double> y{2, 4, 6, 8, 10};
  std::vector<double> w;
  for (double yi : y) w.push_back(1.15 * yi);
  auto s = ga::width_slope(y, w);
  EXPECT_NEAR(s.slope_origin, 1.15, 1e-14);
  EXPECT_NEAR(s.slope_origin_error, 0.0, 1e-12);
  EXPECT_NEAR(s.slope, 1.15, 1e-13);
  EXPECT_NEAR(s.intercept, 0.0, 1e-12);
  EXPECT_NEAR(s.slope_error, 0.0, 1e-12);
  w.clear();
  for (double yi : y) w.push_back(0.7 + 1.3 * yi);
  s = ga::width_slope(y, w);
  EXPECT_NEAR(s.slope, 1.3, 1e-13);
  EXPECT_NEAR(s.intercept, 0.7, 1e-12);

  s = ga::width_slope({1, 2, 3, 4}, {1, 3, 2, std::nan("")});  // the NaN width is skipped
  EXPECT_EQ(s.n, 3);
  EXPECT_NEAR(s.slope_origin, 13.0 / 14.0, 1e-14);
  EXPECT_NEAR(s.slope_origin_error, std::sqrt((378.0 / 196.0) / 2.0 / 14.0), 1e-14);
  EXPECT_NEAR(s.slope, 0.5, 1e-14);
  EXPECT_NEAR(s.intercept, 1.0, 1e-14);
  EXPECT_NEAR(s.slope_error, std::sqrt(1.5 / 2.0), 1e-14);
  EXPECT_NEAR(s.intercept_error, std::sqrt(1.5 * (1.0 / 3.0 + 4.0 / 2.0)), 1e-14);
}

// Reference: σ_yy is odd under y → −y for a vertical force in a linear medium (compression below,
// equal dilatation above), σ_xy even. A 10% weaker dilatation gives 0.1.
TEST(StaticProfile, SymmetryOfCompressionAndDilatation) {
  const auto x = grid(-20, 20, 1.0);
  const auto below = ga::flamant_profile(x, -5.0, 1.0);
  std::vector<double> above(below), weaker(below);
  for (double& v : above) v = -v;
  for (double& v : weaker) v = -0.9 * v;
  EXPECT_NEAR(ga::symmetry(below, above), 0.0, 1e-15);
  EXPECT_NEAR(ga::symmetry(below, weaker), 0.1, 1e-12);
  EXPECT_NEAR(ga::symmetry(below, below, ga::Parity::even), 0.0, 1e-15);
  EXPECT_NEAR(ga::symmetry(below, below), 2.0, 1e-12);  // same sign above: not the mirror image
  EXPECT_TRUE(std::isnan(ga::symmetry(std::vector<double>(3, 0.0), std::vector<double>(3, 1.0))));
  EXPECT_THROW(ga::symmetry({1.0}, {1.0, 2.0}), granwave::InputError);
}
