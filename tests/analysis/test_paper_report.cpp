// The arithmetic of `granwave paper`'s table (analysis/paper_report.h): the agree? column from the
// two error bars, the precision of a number quoted without error, and the fits of Figs. 2 and 3,
// each on numbers worked out by hand.
#include "analysis/paper_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "sim/errors.h"

namespace ga = granwave::analysis;

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
}

TEST(PaperReport, AgreeWithinTwoCombinedStandardErrors) {
  // The width slope the paper quotes (1.15, half a unit of its last digit) against a W/y of 1.48 ± 0.02:
  // 0.33 apart, the band 2 √(0.005² + 0.02²) = 0.041.
  EXPECT_EQ(ga::agree({1.15, 0.005}, {1.48, 0.02}), ga::Agreement::no);
  // The exponent of Fig. 2, 0.27 ± 0.07, against 0.35 ± 0.03: 0.08 apart, the band 0.152.
  EXPECT_EQ(ga::agree({0.27, 0.07}, {0.35, 0.03}), ga::Agreement::yes);
  // At the edge: 1 ± 0.3 against 2 ± 0.4 are 1 apart with a band of exactly 2 × 0.5 = 1.
  EXPECT_EQ(ga::agree({1.0, 0.3}, {2.0, 0.4}), ga::Agreement::yes);
  EXPECT_EQ(ga::agree({1.0, 0.3}, {2.01, 0.4}), ga::Agreement::no);
  EXPECT_EQ(ga::agree({1.0, 0.3}, {1.7, 0.4}, 1.0), ga::Agreement::no);  // 0.7 > 1 × 0.5
  // Exact numbers must be equal; a missing one cannot be judged.
  EXPECT_EQ(ga::agree({4.0, 0.0}, {4.0, 0.0}), ga::Agreement::yes);
  EXPECT_EQ(ga::agree({4.0, 0.0}, {4.001, 0.0}), ga::Agreement::no);
  EXPECT_EQ(ga::agree({4.0, 0.1}, {kNan, 0.0}), ga::Agreement::unknown);
  const ga::PaperRow r = ga::make_row("Fig. 4b", "W/|y|", "1.15", {1.15, 0.005}, {1.48, 0.02}, "");
  EXPECT_EQ(r.agreement, ga::Agreement::no);
  EXPECT_NE(ga::rows_markdown({r}).find("| 1.480 ± 0.020 | **no** |"), std::string::npos) << ga::rows_markdown({r});
}

TEST(PaperReport, QuotedPrecisionIsHalfTheLastDigit) {
  EXPECT_DOUBLE_EQ(ga::quoted_precision("0.860"), 0.0005);
  EXPECT_DOUBLE_EQ(ga::quoted_precision("4.3"), 0.05);
  EXPECT_DOUBLE_EQ(ga::quoted_precision("1.15"), 0.005);
  EXPECT_DOUBLE_EQ(ga::quoted_precision("20"), 0.5);
  EXPECT_DOUBLE_EQ(ga::quoted_precision("2e3"), 500.0);
  EXPECT_NEAR(ga::quoted_precision("1.5e-2"), 0.0005, 1e-18);
  EXPECT_THROW(ga::quoted_precision("about 4"), granwave::InputError);
}

TEST(PaperReport, MeanAndStandardError) {
  // 1, 2, 3, 4: mean 2.5, s² = 5/3, standard error √(5/3)/2.
  const ga::Measured m = ga::mean_error({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(m.value, 2.5);
  EXPECT_NEAR(m.error, std::sqrt(5.0 / 3.0) / 2.0, 1e-15);
  EXPECT_EQ(ga::mean_error({7.0}).error, 0.0);
  EXPECT_TRUE(std::isnan(ga::mean_error({}).value));
}

TEST(PaperReport, PowerLawsOfFigs2And3) {
  // c ∝ p^{1/6} (Hertz) over the paper's pressures is a slope of 1/6 in log–log.
  const std::vector<double> p{2e1, 2e2, 2e3, 2e4, 2e5};
  std::vector<double> c, z;
  for (double v : p) c.push_back(300.0 * std::pow(v / 2e3, 1.0 / 6.0)), z.push_back(3.8 + 0.05 * std::pow(v, 0.27));
  EXPECT_NEAR(ga::fit_power_law(p, c).slope, 1.0 / 6.0, 1e-12);
  // Z − Z_c = A p^a with the paper's Z_c = 3.8 and a = 0.27, Z_c left free: both found.
  const ga::OffsetPowerFit f = ga::fit_offset_power_law(p, z, std::vector<double>(p.size(), 1e-4), 3.0, 3.85);
  EXPECT_NEAR(f.offset, 3.8, 2e-3);
  EXPECT_NEAR(f.fit.slope, 0.27, 2e-3);
  EXPECT_GE(f.offset_error, 0.0);
  EXPECT_LT(f.offset_error, 0.01);
}
