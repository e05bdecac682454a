// The arithmetic of `granwave paper`'s table (analysis/paper_report.h): the agree? column from the
// two error bars, the precision of a number quoted without error, and the fits of Figs. 2 and 3,
// each on numbers worked out by hand.
#include "analysis/paper_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/errors.h"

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

// --- The paper's values: one file (scenes/paper/paper_values.json) ---------------------------

#include <fstream>
#include <regex>
#include <sstream>

#include "analysis/paper_values.h"

namespace {
std::string slurp_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
const std::string kValuesFile = GRANWAVE_SOURCE_DIR "/scenes/paper/paper_values.json";
}  // namespace

// The values built into the binary are the file's, and they are the paper's numbers as its text
// writes them (read off the .tex: "φ ≈ 0.860", "p^{0.27±0.07}", "K_e ∼ p^{1/3}").
TEST(PaperValues, BuiltInAreTheFileAndThePapersWords) {
  const ga::PaperValues file = ga::parse_paper_values(slurp_file(kValuesFile));
  ASSERT_EQ(file.size(), ga::paper_values().size());
  for (const auto& [key, v] : file) {
    const auto& b = ga::paper_value(key);
    EXPECT_EQ(b.text, v.text) << key;
    EXPECT_EQ(b.quote, v.quote) << key;
  }
  EXPECT_DOUBLE_EQ(ga::paper_value("phi_2e3").measured.value, 0.860);
  EXPECT_DOUBLE_EQ(ga::paper_value("phi_2e3").measured.error, 0.0005);  // half the last digit
  EXPECT_DOUBLE_EQ(ga::paper_value("z_exponent").measured.error, 0.07);  // stated
  EXPECT_EQ(ga::paper_value("z_exponent").shown(), "0.27 ± 0.07");
  EXPECT_EQ(ga::paper_value("width_elastic").shown(), "1.30");
  EXPECT_DOUBLE_EQ(ga::paper_value("emt_moduli_exponent").measured.value, 1.0 / 3.0);
  EXPECT_EQ(ga::paper_value("emt_moduli_exponent").measured.error, 0.0);
  EXPECT_EQ(ga::paper_value("width_pressure_dependence").kind, ga::PaperKind::bound);
  EXPECT_TRUE(std::isnan(ga::paper_value("width_pressure_dependence").measured.value));
  EXPECT_THROW(ga::paper_value("no_such_value"), granwave::InputError);
  EXPECT_THROW(ga::parse_paper_values(R"({"values": {"x": {"quantity": "q", "text": "about", "kind": "value",
               "where": "w", "quote": "q"}}})"), granwave::InputError);
}

// One copy: the files that compare with the paper or draw its values hold none of its numbers
// as a literal of their own (each must come from paper_values.json).
TEST(PaperValues, NoOtherTypedCopy) {
  std::vector<std::string> texts;
  for (const auto& [key, v] : ga::paper_values())
    if ((key.rfind("phi_", 0) == 0 || key.rfind("z_", 0) == 0 || key.rfind("width_", 0) == 0) &&
        v.kind != ga::PaperKind::bound)
      texts.push_back(v.text);
  ASSERT_GE(texts.size(), 11u);
  for (const char* file : {"studies/paper_report_md.cpp", "studies/paper_findings.cpp", "studies/paper_results.cpp",
                           "studies/paper_plan.cpp", "analysis/paper_report.cpp",
                           "analysis/report.cpp", "scripts/paper_plots.py", "scripts/figures_fig2.py",
                           "scripts/figures_fig4b.py"}) {
    const std::string src = slurp_file(std::string(GRANWAVE_SOURCE_DIR "/") + file);
    ASSERT_FALSE(src.empty()) << file;
    for (const auto& t : texts) {
      // The number alone: not part of a longer number or a name ("1.15" but not "11.15", "1.150").
      const std::regex literal("(^|[^0-9.A-Za-z_])" + std::regex_replace(t, std::regex("\\."), "\\.") + "($|[^0-9])");
      EXPECT_FALSE(std::regex_search(src, literal)) << file << " types the paper's " << t;
    }
  }
}

// The Python side reads the same file ($GRANWAVE_PAPER_VALUES names another, to show it).
TEST(PaperValues, PythonFiguresReadTheFile) {
  std::string text = slurp_file(kValuesFile);
  const std::string from = R"("text": "0.860")";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), R"("text": "0.999")");
  const std::string copy = ::testing::TempDir() + "/paper_values_changed.json";
  std::ofstream(copy) << text;
  const std::string cmd = "GRANWAVE_PAPER_VALUES=" + copy + " MPLBACKEND=Agg /usr/bin/python3 -c 'import sys; sys.path.insert(0, \"" +
                          GRANWAVE_SOURCE_DIR "/scripts\"); import figures_fig2; print(figures_fig2.PAPER_PHI[-1])' 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256] = {0};
  const std::string out = std::fgets(buf, sizeof buf, p) ? buf : "";
  ::pclose(p);
  EXPECT_EQ(out, "0.999\n");
}

// --- Like for like: the rules of the comparison ----------------------------------------------

// The backbone: rattlers removed repeatedly. A triangle 0-1-2 with a grain 3 hanging on 0, and a
// K4 (4-5-6-7, every grain 3 contacts) with a grain 8 hanging on 4, counted by hand.
TEST(PaperReport, BackboneRemovesRattlersRepeatedly) {
  const std::vector<int> i{0, 1, 2, 0}, j{1, 2, 0, 3};
  EXPECT_DOUBLE_EQ(ga::backbone(4, i, j, 0).z, 8.0 / 4.0);  // all grains: (3 + 2 + 2 + 1) / 4
  const ga::Backbone two = ga::backbone(4, i, j, 2);        // grain 3 goes, the triangle stays
  EXPECT_DOUBLE_EQ(two.z, 2.0);
  EXPECT_DOUBLE_EQ(two.removed_fraction, 0.25);
  const ga::Backbone three = ga::backbone(4, i, j, 3);  // 3 goes, then 0 has 2, then all
  EXPECT_TRUE(std::isnan(three.z));
  EXPECT_DOUBLE_EQ(three.removed_fraction, 1.0);
  const std::vector<int> ki{0, 0, 0, 1, 1, 2, 0}, kj{1, 2, 3, 2, 3, 3, 4};
  const ga::Backbone k4 = ga::backbone(5, ki, kj, 3);
  EXPECT_DOUBLE_EQ(k4.z, 3.0);
  EXPECT_DOUBLE_EQ(k4.removed_fraction, 0.2);
}

// Flamant's half-plane: σ_yy ∝ (1 + (x/d)²)⁻² is half its peak at x = ±d √(√2 − 1), so its FWHM is
// 2√(√2 − 1) d = 1.28719 d at every depth. Sampled every 0.01 with linear interpolation between
// samples, the crossing is off by ≤ step²·|σ''|/(8|σ'|) ~ 1e-5 d at d ≥ 2: tolerance 1e-4.
// A Gaussian load of standard deviation s adds (s²/2)σ'' to first order: the peak falls by 2(s/d)²
// and the half-maximum point moves out by 1.687 (s/d)² d, so W grows by the relative 2.62 (s/d)²
// (u₀ = √(√2 − 1): σ''(u₀) = 1.071, σ'(u₀) = −0.910); fitted with weights d², 2.62 s² n/Σd².
// At s = 0.5, d = 40, 50 that is 3.2e-4, the next order (s/d)⁴ ~ 1e-8: checked to 10 %.
TEST(PaperReport, HalfPlaneWidthIsFlamantsClosedForm) {
  const double closed = 2.0 * std::sqrt(std::sqrt(2.0) - 1.0);
  EXPECT_NEAR(closed, 1.2872, 1e-4);
  EXPECT_NEAR(ga::half_plane_width_slope({2, 5, 10, 18}, 0.0, 0.01), closed, 1e-4);
  const double first_order = 2.62 * 0.25 * 2.0 / (40.0 * 40.0 + 50.0 * 50.0);
  EXPECT_NEAR(ga::half_plane_width_slope({40, 50}, 0.5, 0.01) / closed - 1.0, first_order, 0.1 * first_order);
  // Shallow rows: wider, by less than the first-order figure of the shallowest (the series
  // alternates: the (s/d)⁴ term is negative).
  const double loaded = ga::half_plane_width_slope({2, 3, 4}, 0.5, 0.01);
  EXPECT_GT(loaded, closed + 1e-3);
  EXPECT_LT(loaded, closed * (1.0 + 2.62 * 0.25 * 0.25));
}

// φ carries the protocol spread: 0.8419 ± 0.0009 against the paper's 0.838 (± 0.0005) are 3.8 σ
// apart on the seeds' error alone, within 2σ once the ±0.003 of the protocol is added in
// quadrature (σ = √(0.0009² + 0.003² + 0.0005²) = 0.00317, 2σ = 0.0063 > 0.0039).
TEST(PaperReport, PhiCarriesTheProtocolSpread) {
  EXPECT_DOUBLE_EQ(ga::kPhiProtocolSpread, 0.003);
  const ga::Measured ours{0.8419, 0.0009}, paper{0.838, 0.0005};
  EXPECT_EQ(ga::agree(paper, ours), ga::Agreement::no);
  const ga::Measured with = ga::with_systematic(ours, ga::kPhiProtocolSpread);
  EXPECT_NEAR(with.error, std::sqrt(0.0009 * 0.0009 + 0.003 * 0.003), 1e-15);
  EXPECT_EQ(with.value, ours.value);
  EXPECT_EQ(ga::agree(paper, with), ga::Agreement::yes);
}

// "No appreciable dependence" is a bound: 0.017 ± 0.025 is consistent with none (|b| ≤ 2σ) and
// bounds |b| < 0.017 + 0.05 = 0.067; 0.10 ± 0.02 is 5σ from none.
TEST(PaperReport, ABoundRowShowsItsTwoSigmaBound) {
  const ga::PaperRow r = ga::make_bound_row("Fig. 5a", "slope", "no appreciable pressure dependence", {0.017, 0.025}, "b", "");
  EXPECT_EQ(r.agreement, ga::Agreement::yes);
  EXPECT_EQ(r.ours_text.rfind("|b| < 0.067 (2σ; ", 0), 0u) << r.ours_text;
  EXPECT_EQ(ga::make_bound_row("", "", "", {0.10, 0.02}, "b", "").agreement, ga::Agreement::no);
  EXPECT_EQ(ga::make_bound_row("", "", "", {kNan, 0.02}, "b", "").agreement, ga::Agreement::unknown);
  EXPECT_NE(ga::rows_markdown({r}).find("| no appreciable pressure dependence | |b| < 0.067"), std::string::npos);
}

// Prose from the rule of the table: "within the error" only inside 2σ, else how many σ.
TEST(PaperReport, GapWordsFollowTheAgreementRule) {
  // 1 ± 0.3 against 2 ± 0.4: |Δ| = 1 = 2σ exactly, inside.
  EXPECT_EQ(ga::gap_words({1.0, 0.3}, {2.0, 0.4}), "within the error (|Δ| = 1.0 ≤ 2σ = 1.0)");
  // 1 ± 0.3 against 2.2 ± 0.4: |Δ| = 1.2 = 2.4 σ.
  EXPECT_EQ(ga::gap_words({1.0, 0.3}, {2.2, 0.4}), "|Δ| = 1.2, 2.4 σ");
  const ga::PaperRow r = ga::make_row("Fig. 4b", "W/|y|", "1.15", {1.15, 0.005}, {1.48, 0.02}, "");
  EXPECT_EQ(ga::row_sentence(r), "**W/|y|**: 1.480 ± 0.020 against the paper's 1.15, |Δ| = 0.330, 16.0 σ");
}
