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

// Four realisations with W/y = 1, 2, 3, 4: mean 2.5, sample standard deviation √(5/3), so the
// standard error of a mean of n is √(5/3)/√n, relative to 2.5.
TEST(Trade, RealisationErrorIsTheStandardErrorOfTheMean) {
  std::vector<TradeMeasure> runs;
  for (int k = 1; k <= 4; ++k) {
    TradeMeasure m = plane(k, 0.0, 0.0, 0.5e-3);
    m.width_slope = k;
    runs.push_back(m);
  }
  for (int n : {1, 4, 16}) {
    const TradeError e = realisation_error(runs, n);
    EXPECT_NEAR(e.width_slope, std::sqrt(5.0 / 3.0) / std::sqrt(n) / 2.5, 1e-12);
    EXPECT_NEAR(e.profile, std::sqrt(5.0 / 3.0) / std::sqrt(n) / 2.5, 1e-12);  // every cell the same
    EXPECT_NEAR(e.speed, 0.0, 1e-12);
  }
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
// cheapest value under it; a knob with none under it keeps its most accurate value; the ensemble
// gets the fewest realisations whose σ/√n is under the target.
TEST(Trade, ChoosesTheCheapestSettingUnderEachShare) {
  const std::vector<TradePoint> table = {
      point("dt_safety", "0.3", 1.0, 0.2),   point("dt_safety", "0.2", 2.0, 0.04), point("dt_safety", "0.1", 4.0, 0.01),
      point("dt_safety", "0.05", 8.0, 0.0),  point("every", "50", 1.0, 0.5),       point("every", "1", 3.0, 0.0),
      point("realizations", "4", 40.0, 0.1),
  };
  const TradeChoice c = choose_settings(table, 0.1, "W", true);
  ASSERT_EQ(c.sets.size(), 2u);
  EXPECT_EQ(c.sets[0], "dt_safety=0.2");
  EXPECT_EQ(c.sets[1], "every=1");
  EXPECT_NEAR(c.predicted_error, 0.04, 1e-12);
  // σ of one realisation = 0.1 · √4 = 0.2; (0.2 / 0.1)² = 4 realisations give 0.1, not below: 5.
  EXPECT_EQ(c.realizations, 5);
  EXPECT_LT(c.realization_error, 0.1);
}

}  // namespace
}  // namespace granwave::analysis
