// Ensemble averages (analysis/ensemble.h): mean, standard deviation and standard error of known
// samples, point by point; the cell-by-cell average over the cells common to shifted grids.
#include "analysis/ensemble.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/errors.h"

namespace ga = granwave::analysis;

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
}

TEST(FieldAccumulator, MeanDeviationAndErrorOfKnownSamples) {
  ga::FieldAccumulator acc;
  acc.add({1.0, 10.0, -2.0});
  acc.add({3.0, 10.0, 2.0});
  acc.add({5.0, 10.0, 6.0});
  ASSERT_EQ(acc.samples(), 3u);
  const auto m = acc.mean(), s = acc.std_dev(), e = acc.std_error();
  // Samples 1, 3, 5: mean 3, s² = (4 + 0 + 4)/2 = 4, s = 2, s.e. = 2/√3.
  EXPECT_DOUBLE_EQ(m[0], 3.0);
  EXPECT_DOUBLE_EQ(s[0], 2.0);
  EXPECT_NEAR(e[0], 2.0 / std::sqrt(3.0), 1e-15);
  // A constant point has zero spread.
  EXPECT_DOUBLE_EQ(m[1], 10.0);
  EXPECT_DOUBLE_EQ(s[1], 0.0);
  EXPECT_DOUBLE_EQ(e[1], 0.0);
  // −2, 2, 6: mean 2, s = 4.
  EXPECT_DOUBLE_EQ(m[2], 2.0);
  EXPECT_NEAR(s[2], 4.0, 1e-14);
}

TEST(FieldAccumulator, WelfordIsStableForALargeOffset) {
  // Naive Σx² − n x̄² loses every digit here; Welford keeps them.
  ga::FieldAccumulator acc(1);
  for (double v : {1e9 + 4.0, 1e9 + 7.0, 1e9 + 13.0, 1e9 + 16.0}) acc.add({v});
  EXPECT_DOUBLE_EQ(acc.mean()[0], 1e9 + 10.0);
  EXPECT_NEAR(acc.std_dev()[0], std::sqrt(30.0), 1e-6);  // (36 + 9 + 9 + 36)/3 = 30
}

TEST(FieldAccumulator, SkipsNonFiniteValuesPointByPoint) {
  ga::FieldAccumulator acc(2);
  acc.add({1.0, kNan});
  acc.add({3.0, 4.0});
  acc.add({kNan, std::numeric_limits<double>::infinity()});
  EXPECT_EQ(acc.counts()[0], 2);
  EXPECT_EQ(acc.counts()[1], 1);
  EXPECT_DOUBLE_EQ(acc.mean()[0], 2.0);
  EXPECT_DOUBLE_EQ(acc.mean()[1], 4.0);
  EXPECT_TRUE(std::isnan(acc.std_dev()[1]));  // one value: no spread estimate
  EXPECT_TRUE(std::isnan(acc.std_error()[1]));
}

TEST(FieldAccumulator, RejectsASampleOfAnotherSize) {
  ga::FieldAccumulator acc;
  acc.add({1.0, 2.0});
  EXPECT_THROW(acc.add({1.0}), granwave::InputError);
}

TEST(ScalarStats, OfAList) {
  const ga::ScalarStats s = ga::scalar_stats({2.0, 4.0, kNan, 6.0});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.std_dev, 2.0);
  EXPECT_NEAR(s.std_error, 2.0 / std::sqrt(3.0), 1e-15);
  EXPECT_TRUE(std::isnan(ga::scalar_stats({}).mean));
}

namespace {
/// A field whose values encode the cell, v = 100 ix + iy + offset.
ga::ResponseField coded(int ix_min, int nx, int iy_min, int ny, double offset) {
  ga::ResponseField f;
  f.ix_min = ix_min;
  f.nx = nx;
  f.iy_min = iy_min;
  f.ny = ny;
  for (int ix = ix_min; ix < ix_min + nx; ++ix) f.x.push_back(ix + 0.01 * offset);
  for (int iy = iy_min; iy < iy_min + ny; ++iy)
    for (int ix = ix_min; ix < ix_min + nx; ++ix) {
      const double v = 100.0 * ix + iy + offset;
      f.xx.push_back(v);
      f.yy.push_back(2 * v);
      f.xy.push_back(-v);
    }
  return f;
}
}  // namespace

TEST(AverageFields, CellByCellOverTheCommonCells) {
  // Three realisations on grids of different extent; cells are indexed from the force.
  const std::vector<ga::ResponseField> fields{coded(-3, 7, -5, 11, 0.0), coded(-2, 5, -6, 11, 3.0),
                                              coded(-4, 9, -4, 8, 6.0)};
  const ga::ResponseField m = ga::average_fields(fields);
  EXPECT_EQ(m.ix_min, -2);
  EXPECT_EQ(m.nx, 5);
  EXPECT_EQ(m.iy_min, -4);
  EXPECT_EQ(m.ny, 8);  // rows −4 … 3 are in all three
  EXPECT_EQ(m.samples, 3);
  ASSERT_TRUE(m.has_errors());
  for (int iy = -4; iy <= 3; ++iy)
    for (int ix = -2; ix <= 2; ++ix) {
      const std::size_t k = m.index(ix, iy);
      // Offsets 0, 3, 6: mean 3, s = 3, s.e. = √3.
      EXPECT_DOUBLE_EQ(m.xx[k], 100.0 * ix + iy + 3.0);
      EXPECT_DOUBLE_EQ(m.yy[k], 2 * (100.0 * ix + iy + 3.0));
      EXPECT_DOUBLE_EQ(m.xy[k], -(100.0 * ix + iy + 3.0));
      EXPECT_NEAR(m.xx_error[k], std::sqrt(3.0), 1e-12);
      EXPECT_NEAR(m.yy_error[k], 2 * std::sqrt(3.0), 1e-12);
      EXPECT_NEAR(m.xy_error[k], std::sqrt(3.0), 1e-12);
    }
  EXPECT_NEAR(m.x[0], -2.0 + 0.03, 1e-12);  // mean column centroid
}

TEST(AverageFields, OneRealisationHasNoErrors) {
  const ga::ResponseField m = ga::average_fields({coded(-1, 3, -1, 3, 0.0)});
  EXPECT_FALSE(m.has_errors());
  EXPECT_EQ(m.samples, 1);
  EXPECT_DOUBLE_EQ(m.yy[m.index(1, 1)], 2 * 101.0);
}

TEST(AverageFields, RejectsEmptyMalformedAndDisjoint) {
  EXPECT_THROW(ga::average_fields({}), granwave::InputError);
  ga::ResponseField bad = coded(0, 3, 0, 3, 0);
  bad.yy.pop_back();
  EXPECT_THROW(ga::average_fields({bad}), granwave::InputError);
  EXPECT_THROW(ga::average_fields({coded(0, 3, 0, 3, 0), coded(5, 3, 0, 3, 0)}), granwave::InputError);
}
