// Estimators of the ensemble-mean response (analysis/estimators.h) on synthetic ensembles: a known
// field (the elastic strip's response, or Flamant's) plus independent Gaussian noise of known
// variance per realisation and cell. What is known exactly: the estimand (the estimator applied to
// the noiseless field) and, for the misfit, ‖μ − r‖/‖r‖ by construction. The estimates must recover
// them within their stated errors at every noise level and every number of realisations, where
// the FWHM of the sampled mean profile (the estimator before issue 18) drifts with k.
#include "analysis/estimators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/elastic.h"
#include "analysis/profile_fit.h"
#include "analysis/statics.h"

namespace ga = granwave::analysis;

namespace {

/// The paper's cell: L_x = 40 l, walls 20 l below and above the force, rough, ν = 0.28.
ga::Geometry strip_geometry() {
  ga::Geometry g;
  g.lx = 40.0;
  g.force_height = 20.0;
  g.strip_height = 40.0;
  g.nu = 0.28;
  g.rough = true;
  return g;
}

/// The rough strip's σ per unit force on cells ix = −20 … 19, iy = −19 … 19 (x = ix, y = iy).
ga::ResponseField strip_field(const ga::Geometry& g) {
  ga::ResponseField f;
  f.ix_min = -20, f.nx = 40, f.iy_min = -19, f.ny = 39;
  for (int ix = f.ix_min; ix < f.ix_min + f.nx; ++ix) f.x.push_back(ix);
  std::vector<double> depths;
  for (int iy = f.iy_min; iy < f.iy_min + f.ny; ++iy) depths.push_back(-iy);
  ga::elastic::ElasticProblem p;
  p.kind = ga::elastic::ElasticProblem::Kind::Strip;
  p.walls = ga::elastic::ElasticProblem::Walls::Rough;
  p.height = g.strip_height;
  p.width = g.lx;
  p.nu = g.nu;
  p.force_height = g.force_height;
  const ga::elastic::StressProfile s = ga::elastic::solve(p, f.x, depths);
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const auto xx = s.row(s.sigma_xx, i), yy = s.row(s.sigma_yy, i), xy = s.row(s.sigma_xy, i);
    f.xx.insert(f.xx.end(), xx.begin(), xx.end());
    f.yy.insert(f.yy.end(), yy.begin(), yy.end());
    f.xy.insert(f.xy.end(), xy.begin(), xy.end());
  }
  return f;
}

/// k realisations: `truth` plus N(0, noise²) in every cell and component.
std::vector<ga::ResponseField> noisy(const ga::ResponseField& truth, int k, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  std::vector<ga::ResponseField> out(static_cast<std::size_t>(k), truth);
  for (auto& f : out)
    for (auto* v : {&f.xx, &f.yy, &f.xy})
      for (double& c : *v) c += n(rng);
  return out;
}

/// W/|y| below the force of the FWHM of the sampled mean profile: the estimator before issue 18.
double sampled_fwhm_slope(const ga::StaticAnalysis& s) {
  std::vector<double> d, w;
  for (const auto& r : s.rows)
    if (r.y < 0) d.push_back(-r.y), w.push_back(r.fwhm.width);
  return ga::width_slope(d, w).slope_origin;
}

}  // namespace

TEST(WidthFit, FlamantsHalfPlaneProfileHasItsClosedFormWidth) {
  // Flamant's σ_yy = (2/π)(f/y)(1 + x²/y²)⁻² has FWHM 2√(√2 − 1)|y| = 1.2872|y| (half of the peak
  // where (1 + u²)² = 2). It is in the model's family (m = 2, b = |y|), so the fit is exact.
  std::vector<double> x;
  for (int i = -60; i <= 60; ++i) x.push_back(0.5 * i);
  for (double y : {-4.0, -10.0}) {
    ga::Profile p;
    p.y = y;
    p.x = x;
    p.value = ga::flamant_profile(x, y, 1.0);
    const ga::WidthFit w = ga::fit_width(p, 0.0);
    EXPECT_NEAR(w.width / std::abs(y), 2.0 * std::sqrt(std::sqrt(2.0) - 1.0), 1e-6) << "y = " << y;
    EXPECT_NEAR(w.fit.param("m"), 2.0, 1e-5);
    EXPECT_NEAR(w.fit.param("amplitude"), 1.0, 1e-5);
  }
}

TEST(WidthFit, PeriodicImagesAreSummed) {
  // A row of a periodic box holds the images of the peak: L = 40, b = 15, m = 2 sampled on one
  // period, the fit with the period recovers b and m; without images it could not.
  std::vector<double> x, v;
  for (int i = -20; i < 20; ++i) x.push_back(i), v.push_back(ga::width_model(i, 0.8, 15.0, 2.0, 40.0));
  ga::Profile p;
  p.y = -12.0;
  p.x = x;
  p.value = v;
  const ga::WidthFit w = ga::fit_width(p, 40.0);
  EXPECT_NEAR(w.fit.param("b"), 15.0, 1e-4);
  EXPECT_NEAR(w.fit.param("m"), 2.0, 1e-4);
  // The FWHM of the periodic curve: where it is half its value at 0, found here by a scan.
  const double half = 0.5 * ga::width_model(0.0, 0.8, 15.0, 2.0, 40.0);
  double xh = 0.0;
  while (ga::width_model(xh, 0.8, 15.0, 2.0, 40.0) > half) xh += 1e-4;
  EXPECT_NEAR(w.width, 2.0 * xh, 2e-4);
}

TEST(Estimators, WidthSlopeOfANoisyStripEnsembleIsUnbiasedAtEveryNoiseLevelAndK) {
  const ga::Geometry g = strip_geometry();
  const ga::ResponseField truth = strip_field(g);
  const ga::StaticAnalysis exact = ga::analyze_static(truth, g);
  const double target = ga::static_estimates({truth}, exact, g).width_slope_below.plain;  // the estimand
  // The model's shape error on this noiseless field: the fitted width against the sampled FWHM,
  // which is exact here (no noise). It is what the estimand differs from "the FWHM of μ" by.
  EXPECT_NEAR(target, sampled_fwhm_slope(exact), 0.03 * target);
  // Noise of 2 %, 5 % and 15 % of the peak σ_yy at 10 l below the force, per cell and realisation
  // (the default scene's single packings are at about 10 %).
  double peak10 = 0.0;
  for (double v : exact.rows[9].yy) peak10 = std::max(peak10, v);
  std::mt19937_64 rng(7);
  int inside = 0, trials = 0;
  for (double level : {0.02, 0.05, 0.15})
    for (int k : {2, 4, 8, 16}) {
      for (int t = 0; t < 3; ++t) {
        const auto fields = noisy(truth, k, level * peak10, rng);
        const ga::Estimate e = ga::static_estimates(fields, exact, g).width_slope_below;
        ASSERT_TRUE(std::isfinite(e.value) && e.error > 0) << "noise " << level << ", k = " << k;
        // Each estimate within 4 of its errors (a 6e-5 two-sided chance for a calibrated Gaussian).
        EXPECT_LE(std::abs(e.value - target), 4.0 * e.error) << "noise " << level << ", k = " << k << ": "
                                                             << e.value << " +- " << e.error << " vs " << target;
        inside += std::abs(e.value - target) <= e.error;
        ++trials;
      }
    }
  // Calibration: one error should cover about 68 % of 36 trials; at least half (a 2-sided binomial
  // tail of < 1 % for p = 0.68) and not nearly all (the errors are not inflated).
  EXPECT_GE(inside, trials / 2) << inside << " of " << trials;
  EXPECT_LE(inside, trials - 2) << inside << " of " << trials;
}

TEST(Estimators, SampledFwhmOfTheMeanDriftsWithKWhereTheEstimateDoesNot) {
  // The bias that issue 18 measured (W/|y| 1.12, 1.28, 1.45, 1.53 for k = 1, 2, 6, 48): the
  // sampled FWHM of a noisy mean narrows as the noise grows. At 15 % noise the old estimator at
  // k = 2 is off by many of its own errors; the new one stays within its error of the k = 32 value.
  const ga::Geometry g = strip_geometry();
  const ga::ResponseField truth = strip_field(g);
  double peak10 = 0.0;
  for (double v : ga::analyze_static(truth, g).rows[9].yy) peak10 = std::max(peak10, v);
  std::mt19937_64 rng(11);
  const auto all = noisy(truth, 32, 0.15 * peak10, rng);
  const std::vector<ga::ResponseField> two(all.begin(), all.begin() + 2);
  const ga::StaticAnalysis mean2 = ga::analyze_static(ga::average_fields(two), g);
  const ga::StaticAnalysis mean32 = ga::analyze_static(ga::average_fields(all), g);
  const ga::Estimate e2 = ga::static_estimates(two, mean2, g).width_slope_below;
  const ga::StaticEstimates e32 = ga::static_estimates(all, mean32, g);
  const double exact_fwhm = sampled_fwhm_slope(ga::analyze_static(truth, g));
  EXPECT_LT(sampled_fwhm_slope(mean2), exact_fwhm - 0.05) << "the old estimator's bias at k = 2";
  EXPECT_LE(std::abs(e2.value - e32.width_slope_below.value), 2.0 * e2.error);
  // The convergence the summaries print: k/4, k/2, k.
  ASSERT_EQ(e32.width_convergence.size(), 3u);
  EXPECT_EQ(e32.width_convergence[0].realizations, 8);
  EXPECT_EQ(e32.width_convergence[1].realizations, 16);
  EXPECT_EQ(e32.width_convergence[2].realizations, 32);
  EXPECT_TRUE(e32.settled);
}

TEST(Estimators, MisfitWithTheNoiseRemovedRecoversAKnownMisfit) {
  // μ = r (1 + 0.1 cos(2πx/L)) against the reference r: ‖μ − r‖/‖r‖ is known exactly. The naive
  // ‖σ̄ − r‖/‖r‖ grows with the noise; the estimate does not.
  const ga::Geometry g = strip_geometry();
  const ga::ResponseField ref = strip_field(g);
  ga::ResponseField mu = ref;
  for (int iy = mu.iy_min; iy < mu.iy_min + mu.ny; ++iy)
    for (int ix = mu.ix_min; ix < mu.ix_min + mu.nx; ++ix) {
      const std::size_t i = mu.index(ix, iy);
      const double shape = 0.1 * std::cos(2.0 * M_PI * ix / g.lx);
      mu.xx[i] *= 1.0 + shape, mu.yy[i] *= 1.0 + shape, mu.xy[i] *= 1.0 + shape;
    }
  const ga::StaticAnalysis exact = ga::analyze_static(mu, g);
  std::size_t strip = 0;
  for (std::size_t r = 0; r < exact.references.size(); ++r)
    if (exact.references[r].name == "strip_rough") strip = r;
  // The misfit of σ_yy below the force by construction (the reference is the strip itself).
  double d2 = 0.0, r2 = 0.0;
  for (int iy = -19; iy < 0; ++iy)
    for (int ix = ref.ix_min; ix < ref.ix_min + ref.nx; ++ix) {
      const std::size_t i = ref.index(ix, iy);
      d2 += (mu.yy[i] - ref.yy[i]) * (mu.yy[i] - ref.yy[i]);
      r2 += ref.yy[i] * ref.yy[i];
    }
  const double known = std::sqrt(d2 / r2);
  double peak10 = 0.0;
  for (double v : exact.rows[9].yy) peak10 = std::max(peak10, v);
  std::mt19937_64 rng(5);
  for (double level : {0.02, 0.1, 0.3})
    for (int k : {2, 8, 32}) {
      const auto fields = noisy(mu, k, level * peak10, rng);
      const ga::StaticEstimates e = ga::static_estimates(fields, exact, g);
      ASSERT_EQ(e.references[strip], "strip_rough");
      const ga::Estimate& m = e.misfit_yy[strip];
      EXPECT_LE(std::abs(m.value - known), 4.0 * m.error + 1e-3 * known)
          << "noise " << level << ", k = " << k << ": " << m.value << " +- " << m.error << " vs " << known;
      if (level == 0.3 && k == 2) {
        EXPECT_GT(ga::analyze_static(ga::average_fields(fields), g).references[strip].rms_yy, 1.5 * known)
            << "the naive misfit's bias";
      }
    }
}

TEST(Estimators, WallShearIsTheFittedAmplitudeNotTheNoisyMaximum) {
  // A field that is the rough strip: the wall shear estimate is the reference's own peak |σ_xy| on
  // the row nearest the bottom wall, within its error, at any noise; the noisy sample maximum is
  // biased up.
  const ga::Geometry g = strip_geometry();
  const ga::ResponseField truth = strip_field(g);
  const ga::StaticAnalysis exact = ga::analyze_static(truth, g);
  const ga::StaticEstimates e0 = ga::static_estimates({truth}, exact, g);
  ASSERT_EQ(e0.wall_row_y, -19.0);
  double peak = 0.0;
  for (double v : exact.rows.front().xy) peak = std::max(peak, std::abs(v));
  EXPECT_NEAR(e0.wall_shear.plain, peak, 1e-9 * peak);
  std::mt19937_64 rng(3);
  const auto fields = noisy(truth, 4, 0.5 * peak, rng);
  const ga::StaticAnalysis mean = ga::analyze_static(ga::average_fields(fields), g);
  const ga::Estimate w = ga::static_estimates(fields, mean, g).wall_shear;
  EXPECT_LE(std::abs(w.value - peak), 4.0 * w.error);
  double noisy_max = 0.0;
  for (double v : mean.rows.front().xy) noisy_max = std::max(noisy_max, std::abs(v));
  EXPECT_GT(noisy_max, peak + 2.0 * w.error) << "the sampled maximum's bias";
}

TEST(Estimators, SymmetryWithTheNoiseRemovedIsZeroForAMirrorSymmetricMean) {
  // The strip with the force halfway between its walls: σ_xx, σ_yy are exactly odd and σ_xy even
  // in y, so the symmetry of μ is 0. The naive ratio of a noisy mean is not; the estimate is,
  // within its error.
  const ga::Geometry g = strip_geometry();
  const ga::ResponseField truth = strip_field(g);
  const ga::StaticAnalysis exact = ga::analyze_static(truth, g);
  EXPECT_LT(ga::static_estimates({truth}, exact, g).symmetry_yy.plain, 1e-6);
  double peak10 = 0.0;
  for (double v : exact.rows[9].yy) peak10 = std::max(peak10, v);
  std::mt19937_64 rng(13);
  for (int k : {2, 8}) {
    const auto fields = noisy(truth, k, 0.15 * peak10, rng);
    const ga::StaticEstimates e = ga::static_estimates(fields, exact, g);
    for (const ga::Estimate* s : {&e.symmetry_xx, &e.symmetry_yy, &e.symmetry_xy})
      EXPECT_LE(s->value, 4.0 * s->error) << "k = " << k << ": " << s->value << " +- " << s->error;
    const double naive = ga::analyze_static(ga::average_fields(fields), g).symmetry_yy.mean;
    EXPECT_GT(naive, 0.1) << "the naive ratio's bias";
    EXPECT_LT(e.symmetry_yy.value + e.symmetry_yy.error, 0.5 * naive) << "the estimate resolves the bias";
  }
}
