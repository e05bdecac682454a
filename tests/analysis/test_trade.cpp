// analysis/trade.h: the errors of a trade point, the standard error of a realisation average, and
// the choice of settings for a target error, against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/trade.h"

namespace granwave::analysis {
namespace {

/// A field σ_yy/f = a + b x + c y on a 5 × 4 grid of cells of side h below the force.
TradeMeasure plane(double a, double b, double c, double h) {
  TradeMeasure m;
  for (int i = 0; i < 5; ++i) m.col_x.push_back((i - 2) * h);
  for (int j = 4; j >= 1; --j) m.row_y.push_back(-j * h);
  for (double y : m.row_y)
    for (double x : m.col_x) {
      m.x.push_back(x);
      m.y.push_back(y);
      m.yy.push_back(a + b * x + c * y);
    }
  m.width_slope = 1.5;
  m.speed = 100.0;
  m.a_time = {1e-6, 2e-6};
  m.b_time = {3e-6, 4e-6};
  m.probe_x = {0.0, 0.0};
  m.probe_y = {-1e-3, -2e-3};
  return m;
}

// Bilinear interpolation reproduces a plane exactly, at any point between the cells, and gives
// NaN outside the rows and columns it has.
TEST(Trade, InterpolationIsExactOnAPlaneAndNanOutside) {
  const TradeMeasure m = plane(2.0, 3.0, -5.0, 0.5e-3);
  EXPECT_NEAR(interpolate_below(m, 0.13e-3, -1.27e-3), 2.0 + 3.0 * 0.13e-3 - 5.0 * -1.27e-3, 1e-12);
  EXPECT_TRUE(std::isnan(interpolate_below(m, 0.0, -0.1e-3)));  // above the top analysed row
  EXPECT_TRUE(std::isnan(interpolate_below(m, 5e-3, -1e-3)));
}

// Errors against a reference: W/y, speed and times relative; the profile's relative L2 of a field
// 1 % larger everywhere is 1 %; a field on a finer grid of the same plane has no profile error.
TEST(Trade, ErrorsAreRelativeToTheReference) {
  const TradeMeasure ref = plane(2.0, 0.0, 0.0, 0.5e-3);
  TradeMeasure t = plane(2.02, 0.0, 0.0, 0.5e-3);
  t.width_slope = 1.65;
  t.speed = 90.0;
  t.a_time = {1.1e-6, 2e-6};
  t.b_time = {3e-6, 3.6e-6};
  const TradeError e = trade_error(t, ref);
  EXPECT_NEAR(e.width_slope, 0.1, 1e-12);
  EXPECT_NEAR(e.speed, 0.1, 1e-12);
  EXPECT_NEAR(e.profile, 0.01, 1e-12);
  EXPECT_NEAR(e.a_time, 0.1, 1e-12);
  EXPECT_NEAR(e.b_time, 0.1, 1e-12);
  EXPECT_NEAR(e.of("arrival"), 0.1, 1e-12);
  const TradeError fine = trade_error(plane(1.0, 4.0, 2.0, 0.25e-3), plane(1.0, 4.0, 2.0, 0.5e-3));
  EXPECT_NEAR(fine.profile, 0.0, 1e-12);
  // Probes elsewhere (another cell): no arrival comparison.
  TradeMeasure moved = t;
  moved.probe_y = {-1.5e-3, -3e-3};
  EXPECT_TRUE(std::isnan(trade_error(moved, ref).a_time));
}

// Four realisations with W/y (and σ_yy everywhere) = 1, 2, 3, 4, estimated by their mean: all
// four give 2.5. One realisation is off by 1.5, 0.5, 0.5, 1.5, RMS √(5/4)/2.5 = √0.2 relative; two
// ({1, 2}: 1.5, {3, 4}: 3.5) by 1 each, 0.4; three (one group, {1, 2, 3}: 2) by 0.2; all four by 0.
// The stated error of two is their standard error 0.5 over 1.5 and over 3.5, RMS over the two.
TEST(Trade, RealisationErrorIsTheEstimateAgainstThatOfAll) {
  std::vector<TradeMeasure> runs;
  for (int k = 1; k <= 4; ++k) {
    TradeMeasure m = plane(k, 0.0, 0.0, 0.5e-3);
    m.width_slope = k;
    runs.push_back(m);
  }
  TradeError stated;
  const TradeError one = realisation_error(runs, 1, {}, &stated);
  EXPECT_NEAR(one.width_slope, std::sqrt(0.2), 1e-12);
  EXPECT_NEAR(one.profile, std::sqrt(0.2), 1e-12);  // every cell the same
  EXPECT_NEAR(one.speed, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(stated.width_slope));  // one realisation states no error
  const TradeError two = realisation_error(runs, 2, {}, &stated);
  EXPECT_NEAR(two.width_slope, 0.4, 1e-12);
  EXPECT_NEAR(two.profile, 0.4, 1e-12);
  EXPECT_NEAR(stated.width_slope, std::sqrt((std::pow(0.5 / 1.5, 2) + std::pow(0.5 / 3.5, 2)) / 2), 1e-12);
  EXPECT_NEAR(realisation_error(runs, 3).width_slope, 0.2, 1e-12);
  EXPECT_NEAR(realisation_error(runs, 4).width_slope, 0.0, 1e-12);
  const std::vector<int> counts = {1, 2, 4, 8, 11};
  EXPECT_EQ(realisation_counts(11), counts);
}

TradePoint point(const std::string& knob, const std::string& value, double cpu, double err) {
  TradePoint p;
  p.knob = knob;
  p.value = value;
  p.sets = {knob + "=" + value};
  p.cpu_s = cpu;
  p.error.width_slope = err;
  return p;
}

// Each run knob gets an equal share of the target (two knobs here: half each) and takes its
// cheapest value under it; a knob with none under it keeps its most accurate value. No count of the
// realisation sweep is below the target here (4: 0.1, not below 0.1): the largest is scaled as noise,
// 4 · (0.1 / 0.1)² = 4, so one more than measured, 5.
TEST(Trade, ChoosesTheCheapestSettingUnderEachShare) {
  const std::vector<TradePoint> table = {
      point("dt_safety", "0.3", 1.0, 0.2),   point("dt_safety", "0.2", 2.0, 0.04), point("dt_safety", "0.1", 4.0, 0.01),
      point("dt_safety", "0.05", 8.0, 0.0),  point("every", "50", 1.0, 0.5),       point("every", "1", 3.0, 0.0),
      point("realizations", "1", 10.0, 0.2), point("realizations", "2", 20.0, 0.14),
      point("realizations", "4", 40.0, 0.1), point("realizations", "8", 80.0, 0.0),
  };
  const TradeChoice c = choose_settings(table, 0.1, "W", true);
  ASSERT_EQ(c.sets.size(), 2u);
  EXPECT_EQ(c.sets[0], "dt_safety=0.2");
  EXPECT_EQ(c.sets[1], "every=1");
  EXPECT_NEAR(c.predicted_error, 0.04, 1e-12);
  EXPECT_EQ(c.realizations, 5);
  EXPECT_LT(c.realization_error, 0.1);
}

// The realisation sweep records the measured error of k realisations (bias and noise, against all
// of them). With a bias falling as 1/k these are 0.48, 0.23, 0.108, 0.046, 0.015 for k = 1 … 16
// against 32; for a target of 5 % the fewest below it is 8. (From σ/√k alone, a scatter of 1 %
// of one realisation, two would do; and the reference row, error 0 by definition, is never the
// choice.)
TEST(Trade, ChoosesTheFewestRealisationsWhoseMeasuredErrorIsBelowTheTarget) {
  const std::vector<TradePoint> table = {
      point("dt_safety", "0.1", 1.0, 0.0),      point("realizations", "1", 1.0, 0.48),
      point("realizations", "2", 2.0, 0.23),    point("realizations", "4", 4.0, 0.108),
      point("realizations", "8", 8.0, 0.046),   point("realizations", "16", 16.0, 0.015),
      point("realizations", "32", 32.0, 0.0),
  };
  const TradeChoice c = choose_settings(table, 0.05, "W", true);
  EXPECT_EQ(c.realizations, 8);
  EXPECT_NEAR(c.realization_error, 0.046, 1e-12);
}

// The whole chain on an estimator biased like a ratio of means: 32 realisations whose W/y scatter
// by ±1 % about 1 (alternately 0.99 and 1.01), estimated by the group's mean × (1 + 0.5/k). A group
// of an even count k has mean 1 exactly, so its estimate is 1 + 0.5/k against all's 1 + 0.5/32: the
// measured error of 8 is (0.5/8 − 0.5/32)/(1 + 0.5/32) = 0.04615, of 4 0.1077, and a 5 % target
// takes 8. The stated error, σ/√k of the scatter (1.016 %/√k here), would take 2: the bias is what
// makes the difference, so the choice must be larger than that.
TEST(Trade, RealisationErrorHoldsTheBiasAndTheChoiceFollowsIt) {
  std::vector<TradeMeasure> runs;
  for (int i = 0; i < 32; ++i) {
    TradeMeasure m = plane(1.0, 0.0, 0.0, 0.5e-3);
    m.width_slope = i % 2 == 0 ? 0.99 : 1.01;
    runs.push_back(m);
  }
  const WidthEstimator biased = [&runs](std::size_t first, std::size_t count) {
    double s = 0.0, q = 0.0;
    for (std::size_t i = first; i < first + count; ++i) s += runs[i].width_slope;
    const double mean = s / count;
    for (std::size_t i = first; i < first + count; ++i) q += std::pow(runs[i].width_slope - mean, 2);
    const double se = count > 1 ? std::sqrt(q / (count - 1) / count) : std::nan("");
    return GroupEstimate{mean * (1.0 + 0.5 / count), se * (1.0 + 0.5 / count)};
  };
  std::vector<TradePoint> table = {point("dt_safety", "0.1", 1.0, 0.0)};
  TradeError stated8;
  for (int k : realisation_counts(32)) {
    TradePoint p = point("realizations", std::to_string(k), k, 0.0);
    p.error = realisation_error(runs, k, biased, k == 8 ? &stated8 : &p.stated);
    table.push_back(p);
  }
  const double all = 1.0 + 0.5 / 32;
  EXPECT_NEAR(table[4].error.width_slope, (0.5 / 8 - 0.5 / 32) / all, 1e-12);  // k = 8: one group mean 1 exactly
  EXPECT_NEAR(table[3].error.width_slope, (0.5 / 4 - 0.5 / 32) / all, 1e-12);
  EXPECT_NEAR(table.back().error.width_slope, 0.0, 1e-12);
  EXPECT_LT(stated8.width_slope, 0.01);  // the stated error of 8 knows nothing of the bias
  const TradeChoice c = choose_settings(table, 0.05, "W", true);
  EXPECT_EQ(c.realizations, 8);
  // σ/√k: the sample σ of ±0.01 over 32 is 0.01·√(32/31); (σ/0.05)² < 1, so 2 (the least) would do.
  EXPECT_GT(c.realizations, 2);
}

}  // namespace
}  // namespace granwave::analysis
