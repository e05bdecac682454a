// What granwave writes for a reader: every recorded value with its unit and its digits.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "tests/shared_folder.h"
#include "io/h5.h"

namespace {

namespace fs = std::filesystem;

[[maybe_unused]] ::testing::Environment* const remove_scratch = granwave::test::remove_scratch_at_exit("outputs");

int run(const std::string& args) {
  const int st = std::system((std::string(GRANWAVE_BINARY) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// A tiny packing and a short complete run in one folder, shared by the tests of this file (read only).
const fs::path& run_dir() {
  static const fs::path dir = [] {
    const std::string scene = "name = \"tiny\"\nseed = 3\n[packing]\nn_grains = 300\n[probes]\n"
                              "positions = \"0,-1;0,-2\"\n[run]\nmax_time = 2e-5\n";
    return granwave::test::shared_folder("outputs_run", scene, [&](const fs::path& d) {
      std::ofstream(d / "scene.toml") << scene;
      const std::string scene_file = (d / "scene.toml").string();
      EXPECT_EQ(run("prepare " + scene_file + " --out " + d.string()), 0);
      EXPECT_EQ(run("run " + scene_file + " --out " + d.string()), 0);
    });
  }();
  return dir;
}

// The perturb event holds a force of ~1e-7 N: it is stored in N (not N/m) and its sentence
// gives the force with significant digits (std::to_string printed "0.000000 N").
TEST(OutputsCli, EventsCarryTheirUnitAndSignificantDigits) {
  std::ifstream in(run_dir() / "events.jsonl");
  ASSERT_TRUE(in);
  std::string line;
  int perturb = 0, probe_events = 0;
  const std::regex value_re("\"value\": ([-+0-9.eE]+), \"unit\": \"([^\"]*)\"");
  while (std::getline(in, line)) {
    EXPECT_EQ(line.find("value_N_per_m"), std::string::npos) << line;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(line, m, value_re)) << line;
    const double value = std::stod(m[1]);
    const std::string unit = m[2];
    if (line.find("\"kind\": \"perturb\"") != std::string::npos) {
      ++perturb;
      EXPECT_EQ(unit, "N");
      std::smatch f;
      ASSERT_TRUE(std::regex_search(line, f, std::regex("point force of ([-+0-9.eE]+) N"))) << line;
      // The sentence rounds to 6 significant digits.
      EXPECT_NEAR(std::stod(f[1]), value, 1e-5 * value) << line;
      EXPECT_GT(value, 0.0);
    } else if (line.find("\"probe\": -1") == std::string::npos) {
      ++probe_events;
      EXPECT_EQ(unit, "N/m") << line;
    }
  }
  EXPECT_EQ(perturb, 1);
  EXPECT_GT(probe_events, 0);

  auto f = granwave::h5::File::open((run_dir() / "run.h5").string());
  const auto kind = f.read_strings("/events/kind"), unit = f.read_strings("/events/unit");
  const auto probe = f.read_doubles("/events/probe");
  ASSERT_EQ(kind.size(), unit.size());
  for (std::size_t k = 0; k < kind.size(); ++k)
    EXPECT_EQ(unit[k], kind[k] == "perturb" || kind[k] == "equilibrium" || kind[k] == "max_time" ? "N"
                       : kind[k] == "unstable"                                                   ? "J"
                                                                                                 : "N/m")
        << kind[k] << " (probe " << probe[k] << ")";
}

// The textbook point force (load width 0) is accepted and written like any other load.
TEST(OutputsCli, ElasticAcceptsAPointForce) {
  const fs::path d = granwave::test::fresh_dir("outputs", "elastic_point");
  EXPECT_EQ(run("elastic --problem layer --height 10 --width 20 --load-width 0 --out " + d.string()), 0);
  EXPECT_TRUE(fs::exists(d / "elastic.h5"));
  EXPECT_EQ(run("elastic --problem layer --height 10 --width 20 --load-width -1 --out " + (d / "bad").string()), 2);
}

// run.h5's root attributes name their unit, as packing.h5's do (shear_modulus_Pa).
TEST(OutputsCli, RunRootAttributesNameTheirUnit) {
  auto f = granwave::h5::File::open((run_dir() / "run.h5").string());
  for (const char* a : {"force_x_N", "force_y_N", "mean_force_N", "timestep_s", "damping_per_s"})
    EXPECT_TRUE(f.has_attr("/", a)) << a;
  for (const char* a : {"force_x", "force_y", "mean_force", "timestep", "damping"}) EXPECT_FALSE(f.has_attr("/", a)) << a;
  EXPECT_LT(f.read_attr_double("/", "force_y_N"), 0.0);  // downward
  EXPECT_GT(f.read_attr_double("/", "timestep_s"), 0.0);
}

/// stdout of `granwave <args>` (stderr discarded), and its exit code.
std::string output_of(const std::string& args, int& code) {
  static const fs::path dir = granwave::test::fresh_dir("outputs", "stdout");  // each ctest process has its own root
  const fs::path log = dir / "stdout.txt";
  const int st = std::system((std::string(GRANWAVE_BINARY) + " " + args + " > \"" + log.string() + "\" 2>/dev/null").c_str());
  code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(log);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Help is wrapped at 100 characters (CLI11 2.1 printed each description on one line, up to ~500).
TEST(OutputsCli, HelpLinesAreWrapped) {
  for (const char* cmd : {"", "prepare", "run", "analyze", "render", "figures", "elastic", "green", "info"}) {
    int code = -1;
    const std::string help = output_of(std::string(cmd) + " --help", code);
    EXPECT_EQ(code, 0) << cmd;
    EXPECT_GT(help.size(), 100u) << cmd;
    std::size_t start = 0;
    while (start < help.size()) {
      std::size_t end = help.find('\n', start);
      if (end == std::string::npos) end = help.size();
      std::size_t chars = 0;  // UTF-8 code points
      for (std::size_t i = start; i < end; ++i) chars += (static_cast<unsigned char>(help[i]) & 0xC0) != 0x80;
      EXPECT_LE(chars, 100u) << "granwave " << cmd << " --help: " << help.substr(start, end - start);
      start = end + 1;
    }
  }
}

// analyze takes --threads like the other computing commands; figures takes --quiet.
TEST(OutputsCli, AnalyzeThreadsAndQuietFigures) {
  const std::string run_h5 = (run_dir() / "run.h5").string();
  const fs::path out = granwave::test::fresh_dir("outputs", "analysis");
  EXPECT_EQ(run("analyze " + run_h5 + " --threads 1 --quiet --out " + out.string()), 0);
  int code = -1;
  const std::string said = output_of("figures " + run_h5 + " --quiet --out " + (out / "figures").string(), code);
  EXPECT_EQ(code, 0);
  EXPECT_TRUE(fs::exists(out / "figures" / "fig3a_probes.png"));
  EXPECT_EQ(said.find("wrote"), std::string::npos) << said;
}

// info on run.h5 and analysis.h5 prints their key numbers with units, not only the provenance.
TEST(OutputsCli, InfoPrintsTheKeyNumbers) {
  int code = -1;
  const std::string run_info = output_of("info " + (run_dir() / "run.h5").string(), code);
  EXPECT_EQ(code, 0);
  for (const char* s : {"status                 complete", "timestep", " s\n", "force", " N (f/<f> = ", "events",
                        "steps", "probe series"})
    EXPECT_NE(run_info.find(s), std::string::npos) << "no '" << s << "' in:\n" << run_info;
  const fs::path a = granwave::test::fresh_dir("outputs", "info_analysis");
  ASSERT_EQ(run("analyze " + (run_dir() / "run.h5").string() + " --quiet --out " + a.string()), 0);
  const std::string an_info = output_of("info " + (a / "analysis.h5").string(), code);
  EXPECT_EQ(code, 0);
  for (const char* s : {"wave speed envelope", "wave speed correlation", "wave speed front", " m/s\n", "W/|y| below"})
    EXPECT_NE(an_info.find(s), std::string::npos) << "no '" << s << "' in:\n" << an_info;
}

}  // namespace
