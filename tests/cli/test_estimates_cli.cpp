// The W/|y| estimate on ensembles of real packings (issue 18 §1): `granwave green` makes 24 static
// realisations of a small frictional packing; the estimate from the first k of them (k = 2, 4, 8,
// and disjoint groups of 4) agrees with the 24's within the error it states. Before issue 18 the
// FWHM of the noisy mean drifted from 1.12 ± 0.07 (k = 1) to 1.53 ± 0.02 (k = 48) on the default
// scene: 6 of its own errors. The summaries print the convergence at k/4, k/2, k.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/shared_folder.h"
#include "analysis/estimators.h"
#include "analysis/run_data.h"
#include "analysis/statics.h"

namespace {

namespace fs = std::filesystem;
namespace ga = granwave::analysis;
constexpr int kAll = 24;

struct Ensemble {
  fs::path out;
  std::string stdout_text;
  std::vector<ga::ResponseField> fields;
  ga::Geometry geometry;
};

/// 24 static realisations of 1 000 grains at the paper's 2·10³ N/m, μ = 0.3, made once per ctest run.
const Ensemble& ensemble() {
  static const Ensemble e = [] {
    Ensemble out;
    const std::string scene = "name = \"estimates\"\nseed = 1\n[packing]\nn_grains = 1000\n[run]\n"
                              "method = \"static\"\nfriction = 0.3\n[probes]\npositions = \"1,-2;1,-4\"\n"
                              "snapshot_every = 0\n";
    const std::string flags = " --realizations " + std::to_string(kAll) + " --jobs 2 --threads 1";
    const fs::path d = granwave::test::shared_folder("estimates_green", scene + flags, [&](const fs::path& d) {
      std::ofstream(d / "scene.toml") << scene;
      // What green prints is read too: stdout to a file (run_granwave drops it).
      const std::string cmd = "\"" GRANWAVE_BINARY "\" green " + (d / "scene.toml").string() + flags + " --out " +
                              (d / "out").string() + " > " + (d / "stdout.txt").string() + " 2> " +
                              (d / "stderr.txt").string();
      const int status = std::system(cmd.c_str());
      EXPECT_EQ(status, 0) << granwave::test::slurp(d / "stderr.txt");
    });
    out.out = d / "out";
    out.stdout_text = granwave::test::slurp(d / "stdout.txt");
    for (int k = 0; k < kAll; ++k) {
      const ga::RunData run = ga::read_run((out.out / ("realization_" + std::to_string(k)) / "run.h5").string());
      out.fields.push_back(run.field);
      if (k == 0) out.geometry = ga::geometry_of(run.info, 0.28);
    }
    return out;
  }();
  return e;
}

ga::Estimate width_of(const std::vector<ga::ResponseField>& fields, const ga::Geometry& g) {
  const ga::StaticAnalysis mean = ga::analyze_static(ga::average_fields(fields), g);
  return ga::static_estimates(fields, mean, g).width_slope_below;
}

}  // namespace

TEST(EstimatesCli, WidthSlopeOfFewRealisationsAgreesWithTheLargestEnsembleWithinItsError) {
  const Ensemble& e = ensemble();
  ASSERT_EQ(e.fields.size(), static_cast<std::size_t>(kAll));
  const ga::Estimate all = width_of(e.fields, e.geometry);
  ASSERT_TRUE(std::isfinite(all.value) && all.error > 0) << all.value << " +- " << all.error;
  // W/|y| of granular packings at this pressure is of order one (the paper: 1.15; ours 0.6 – 1.6).
  EXPECT_GT(all.value, 0.3);
  EXPECT_LT(all.value, 3.0);
  int checked = 0;
  for (int k : {2, 4, 8})
    for (int g = 0; (g + 1) * k <= kAll && g < 3; ++g) {
      const std::vector<ga::ResponseField> group(e.fields.begin() + g * k, e.fields.begin() + (g + 1) * k);
      const ga::Estimate w = width_of(group, e.geometry);
      ASSERT_TRUE(std::isfinite(w.value) && w.error > 0) << "k = " << k << ", group " << g;
      // The group is part of the 24, so their difference has about the variance e_k² − e_24²
      // (below e_k²); three errors: a 0.3 % chance each for a calibrated Gaussian error.
      EXPECT_LE(std::abs(w.value - all.value), 3.0 * w.error)
          << "k = " << k << ", group " << g << ": " << w.value << " +- " << w.error << " against " << all.value
          << " +- " << all.error << " of all " << kAll;
      ++checked;
    }
  EXPECT_EQ(checked, 9);
}

TEST(EstimatesCli, GreenPrintsAndWritesTheConvergenceAtAQuarterHalfAndAll) {
  const Ensemble& e = ensemble();
  EXPECT_NE(e.stdout_text.find("convergence     W/|y| below from the first 6:"), std::string::npos) << e.stdout_text;
  EXPECT_NE(e.stdout_text.find(" 12: "), std::string::npos) << e.stdout_text;
  EXPECT_NE(e.stdout_text.find(" 24: "), std::string::npos) << e.stdout_text;
  // Static realisations have no wave: no wave speed line, and no "nan" anywhere in what green prints.
  EXPECT_EQ(e.stdout_text.find("wave speed"), std::string::npos) << e.stdout_text;
  EXPECT_EQ(e.stdout_text.find("nan"), std::string::npos) << e.stdout_text;
  std::ifstream in(e.out / "summary.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"width_slope_below_convergence\""), std::string::npos);
  EXPECT_NE(json.find("\"method\": \"jackknife over realisations\""), std::string::npos);
  std::ifstream md(e.out / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("W/|y| below from the first k realisations: k = 6:"), std::string::npos);
}
