// `granwave analyze` as a user runs it: exit codes, the three files, valid JSON (synthetic run.h5
// files, so no simulation runs here).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "tests/scratch_dir.h"
#include "io/h5.h"
#include "analysis/options.h"
#include "run/scene.h"
#include "tests/cli/scene_synthetic_run.h"

namespace fs = std::filesystem;
namespace ga = granwave::analysis;

namespace {

[[maybe_unused]] ::testing::Environment* const remove_scratch = granwave::test::remove_scratch_at_exit("analyze_cli");

fs::path temp_dir(const std::string& name) { return granwave::test::fresh_dir("analyze_cli", name); }

/// Runs the granwave binary with `args`; returns its exit code.
int run_granwave(const std::string& args) {
  const std::string cmd = std::string(GRANWAVE_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

using granwave::test::slurp;

/// The text parses as one JSON value (NaN or inf would not).
bool is_json(const std::string& t) { return nlohmann::json::accept(t); }

using granwave::test::synthetic_run;

}  // namespace

TEST(AnalyzeCli, MissingOrGarbledRunFileExits2) {
  const fs::path dir = temp_dir("bad");
  EXPECT_EQ(run_granwave("analyze " + (dir / "missing.h5").string()), 2);
  std::ofstream(dir / "run.h5") << "garbage, not HDF5\n";
  EXPECT_EQ(run_granwave("analyze " + (dir / "run.h5").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(run_granwave("analyze"), 2);  // no file given
}

TEST(AnalyzeCli, WritesThreeFilesWithValidSummary) {
  const fs::path dir = temp_dir("ok");
  const granwave::Scene scene = granwave::parse_scene("name = \"synthetic\"\n", "test");
  synthetic_run(dir / "run.h5", scene, 5e-4, 3);
  ASSERT_EQ(run_granwave("analyze " + (dir / "run.h5").string() + " --out " + (dir / "out").string()), 0);
  for (const char* f : {"analysis.h5", "summary.json", "report.md"}) EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  for (const auto& e : fs::directory_iterator(dir / "out")) EXPECT_NE(e.path().extension(), ".tmp");
  const std::string json = slurp(dir / "out" / "summary.json");
  EXPECT_TRUE(is_json(json)) << json.substr(0, 500);
  for (const char* key : {"\"waves\"", "\"speed_envelope_m_per_s\"", "\"width_slope_below\"", "\"follows\": \"strip\"",
                          "\"events_match\": true", "\"best\": \"elastic\"", "\"single_peak\": true"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  const std::string report = slurp(dir / "out" / "report.md");
  EXPECT_NE(report.find("## summary.json"), std::string::npos);
  EXPECT_NE(report.find("follows the strip"), std::string::npos);

  // Default folder: the run file's; --set reaches the stored scene.
  ASSERT_EQ(run_granwave("analyze " + (dir / "run.h5").string() + " --quiet --set analysis.elastic_nu=0.2"), 0);
  EXPECT_NE(slurp(dir / "summary.json").find("\"nu\": 0.2"), std::string::npos);
  EXPECT_EQ(run_granwave("analyze " + (dir / "run.h5").string() + " --set no.such_key=1"), 2);
}

TEST(AnalyzeCli, PackingFileIsNamedAsAPackingWithTheRunToDo) {
  // A packing.h5 carries the scene attribute but no layout_version: it must not read as an old run.h5.
  const fs::path dir = temp_dir("packing");
  const std::string packing = (dir / "packing.h5").string();
  {
    auto f = granwave::h5::File::create(packing);
    f.attr("/", "scene", std::string("name = \"p\"\n"));
    f.write("/grains/x", std::vector<double>{0.0, 1e-3}, "m", "x");
    f.commit();
  }
  const std::string err = (dir / "err.txt").string();
  const int status = std::system((std::string(GRANWAVE_BINARY) + " analyze " + packing + " --quiet > /dev/null 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string text = slurp(err);
  EXPECT_NE(text.find("this is a packing"), std::string::npos) << text;
  EXPECT_NE(text.find("granwave run SCENE --packing " + packing), std::string::npos) << text;
  EXPECT_EQ(text.find("layout version 1"), std::string::npos) << text;
}

// An analysis.h5 or a modes.h5 given where a run.h5 belongs is named for what it is, not taken for a
// run.h5 of an earlier layout (both carry the scene attribute and no layout_version); the same where
// a packing belongs.
TEST(AnalyzeCli, AnalysisOrModesFileIsNamedForWhatItIs) {
  const fs::path dir = temp_dir("not_a_run");
  for (const auto& [name, group, says] : {std::tuple{"analysis.h5", "/statics/x", "this is an analysis.h5"},
                                          std::tuple{"modes.h5", "/moduli/c11", "this is a modes.h5"}}) {
    const std::string path = (dir / name).string();
    {
      auto f = granwave::h5::File::create(path);
      f.attr("/", "scene", std::string("name = \"p\"\n"));
      f.write(group, std::vector<double>{1.0}, "1", "x");
      f.commit();
    }
    const std::string err = (dir / "err.txt").string();
    const int status =
        std::system((std::string(GRANWAVE_BINARY) + " analyze " + path + " --quiet > /dev/null 2> " + err).c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2);
    const std::string text = slurp(err);
    EXPECT_NE(text.find(says), std::string::npos) << text;
    EXPECT_EQ(text.find("layout version 1"), std::string::npos) << text;
    // And where a packing belongs.
    const int again = std::system((std::string(GRANWAVE_BINARY) + " modes /dev/null --packing " + path +
                                   " --out " + (dir / "m").string() + " --quiet > /dev/null 2> " + err).c_str());
    EXPECT_EQ(WEXITSTATUS(again), 2);
    EXPECT_NE(slurp(err).find(std::string(says) + ", not a packing"), std::string::npos) << slurp(err);
  }
}
