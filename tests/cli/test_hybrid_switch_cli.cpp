// The hybrid method's switch when a probe's reflection stays below the detection threshold: it
// switches after the expected reflection time and says so, instead of silently running the full
// dynamics to equilibrium.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "../shared_folder.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;
const auto* kScratch = test::remove_scratch_at_exit("hybrid_switch_cli");

fs::path packing_dir() {
  static const fs::path d = test::shared_packing(
      "name = \"hybrid_switch\"\nseed = 4\n[packing]\nn_grains = 1200\n[run]\nfriction = 0.3\n"
      "method = \"hybrid\"\n[probes]\npositions = \"1,-2;1,-4\"\n");
  return d;
}

std::vector<nlohmann::json> run_events(const std::string& name, const std::string& sets) {
  const fs::path d = test::fresh_dir("hybrid_switch_cli", name);
  fs::copy_file(packing_dir() / "packing.h5", d / "packing.h5");
  const auto r = test::run_granwave(d, "run " + (packing_dir() / "scene.toml").string() + " --out " + d.string() +
                                           " --quiet " + sets, "OMP_NUM_THREADS=1");
  EXPECT_EQ(r.code, 0) << r.err;
  std::vector<nlohmann::json> events;
  std::ifstream in(d / "events.jsonl");
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) events.push_back(nlohmann::json::parse(line));
  return events;
}

const nlohmann::json* find(const std::vector<nlohmann::json>& events, const std::string& kind) {
  for (const auto& e : events)
    if (e["kind"] == kind) return &e;
  return nullptr;
}

// With events.rise_fraction = 1 no reflected front can trigger (the reflected rise would have to
// climb back to the direct peak A), so no probe gets A' or B' — what a large box does when its
// reflection is below the threshold. Before, the hybrid then waited for ever and became a full
// dynamic run; now it switches once the expected reflection time has passed (at most one probe
// sample after it) and its equilibrium event says why. Reference: the same run with the default
// rules has every B' and switches on it; the deadline lies after those B' (the margin 4), so
// the default run's switch is the one it always was, and the no-reflection switch comes later.
TEST(HybridSwitchCli, SwitchesAfterTheExpectedReflectionTimeWithoutAPrimeAndSaysSo) {
  const auto plain = run_events("plain", "");
  const auto* eq_plain = find(plain, "equilibrium");
  ASSERT_NE(eq_plain, nullptr);
  EXPECT_NE(find(plain, "B'"), nullptr);
  EXPECT_EQ(eq_plain->at("rule").get<std::string>().find("no reflected front"), std::string::npos);

  const auto blind = run_events("blind", "--set events.rise_fraction=1");
  EXPECT_EQ(find(blind, "A'"), nullptr);
  EXPECT_EQ(find(blind, "B'"), nullptr);
  const auto* eq = find(blind, "equilibrium");
  ASSERT_NE(eq, nullptr);
  const std::string rule = eq->at("rule").get<std::string>();
  EXPECT_NE(rule.find("hybrid: transient recorded"), std::string::npos) << rule;
  EXPECT_NE(rule.find("no reflected front A' at probe 0, 1"), std::string::npos) << rule;
  EXPECT_NE(rule.find("below the detection threshold"), std::string::npos) << rule;
  const double t_plain = eq_plain->at("time_s").get<double>(), t_blind = eq->at("time_s").get<double>();
  EXPECT_GT(t_blind, t_plain);
  // Far short of the full dynamics to rest (on the old code: the dynamics' equilibrium event,
  // ~2·10⁻⁴ s at the default damping).
  EXPECT_LT(t_blind, 4.0 * t_plain);
}

}  // namespace
}  // namespace granwave
