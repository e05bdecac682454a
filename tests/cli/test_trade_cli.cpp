// `granwave trade` and `--target-error` (issue 11 §1, §2) on a small scene: the settings chosen
// from the measured trade reach the target error against a run at the most accurate settings, with
// less work than the defaults, and the choice is recorded in the outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "analysis/analysis.h"
#include "io/trade_file.h"
#include "io/h5.h"
#include "../scratch_dir.h"

namespace {

namespace fs = std::filesystem;
const auto* kScratch = granwave::test::remove_scratch_at_exit("trade_cli");
using granwave::test::run_granwave;

const char* kScene = "name = \"trade\"\nseed = 4\n[packing]\nn_grains = 1000\n[probes]\npositions = \"1,-2;0,-3\"\n";

struct Outcome {
  double width_slope = 0.0;  // [1]
  double steps = 0.0;        // [1] the last step of the run
};

Outcome outcome(const std::string& run_h5) {
  const granwave::analysis::RunData d = granwave::analysis::read_run(run_h5);
  Outcome o;
  o.width_slope = granwave::analysis::analyze_run(d, 0.2).statics.slope_below.slope_origin;
  for (const auto& e : d.events) o.steps = std::max(o.steps, static_cast<double>(e.step));
  return o;
}

// The accurate run is the most accurate setting of every run knob the trade measured (dt_safety
// 0.05, the tightest tolerances, the dynamics, every step sampled); the defaults are the scene's.
// With a loose target (5 % in W/y, 5 % in the profile) the chosen run must be within it of the
// accurate run, and take fewer steps than the default run (which goes to equilibrium dynamically).
TEST(TradeCli, TargetErrorReachesTheTargetWithLessWorkThanTheDefaults) {
  const fs::path dir = granwave::test::fresh_dir("trade_cli", "target");
  std::ofstream(dir / "small.toml") << kScene;
  const std::string scene = (dir / "small.toml").string(), one = "OMP_NUM_THREADS=1";
  ASSERT_EQ(run_granwave(dir, "trade " + scene + " --quick --no-plot --quiet --out " + (dir / "trade").string(), one).code, 0);
  const std::string table = (dir / "trade" / "trade.h5").string();
  ASSERT_TRUE(fs::exists(dir / "trade" / "trade.md"));
  const auto points = granwave::io::read_trade(table).points;
  for (const char* knob : {"dt_safety", "tolerances", "method", "every", "cell", "realizations", "N"})
    EXPECT_TRUE(std::any_of(points.begin(), points.end(), [&](const auto& p) { return p.knob == knob; })) << knob;
  // A rerun finds every point measured and runs nothing again: the same costs to the bit (a new
  // run would have its own wall time).
  ASSERT_EQ(run_granwave(dir, "trade " + scene + " --quick --no-plot --quiet --out " + (dir / "trade").string(), one).code, 0);
  const auto again = granwave::io::read_trade(table).points;
  ASSERT_EQ(again.size(), points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(again[k].cost_s, points[k].cost_s) << points[k].knob << " " << points[k].value;
    const double w0 = points[k].error.width_slope, w1 = again[k].error.width_slope;
    EXPECT_TRUE(w0 == w1 || (std::isnan(w0) && std::isnan(w1))) << points[k].knob << " " << points[k].value;
  }

  ASSERT_EQ(run_granwave(dir, "prepare " + scene + " --quiet --out " + (dir / "p").string(), one).code, 0);
  const std::string pk = " --quiet --packing " + (dir / "p" / "packing.h5").string() + " --out ";
  ASSERT_EQ(run_granwave(dir, "run " + scene + pk + (dir / "accurate").string() +
                                  " --set run.dt_safety=0.05 --set run.kinetic_tolerance=1e-9"
                                  " --set run.residual_tolerance=1e-7 --set probes.every=1",
                         one).code,
            0);
  ASSERT_EQ(run_granwave(dir, "run " + scene + pk + (dir / "default").string(), one).code, 0);
  const Outcome accurate = outcome((dir / "accurate" / "run.h5").string());
  const Outcome defaults = outcome((dir / "default" / "run.h5").string());
  for (const char* quantity : {"W", "profile"}) {
    const fs::path out = dir / (std::string("chosen_") + quantity);
    const auto r = run_granwave(dir, "run " + scene + pk + out.string() + " --target-error 0.05 --quantity " + quantity +
                                         " --trade " + table, one);
    ASSERT_EQ(r.code, 0) << r.err;
    const Outcome chosen = outcome((out / "run.h5").string());
    EXPECT_LT(std::abs(chosen.width_slope - accurate.width_slope), 0.05 * accurate.width_slope) << quantity;
    EXPECT_LT(chosen.steps, defaults.steps) << quantity;
    const auto f = granwave::h5::File::open((out / "run.h5").string());
    EXPECT_FALSE(f.read_attr_string("/", "target_settings").empty());
    EXPECT_NE(f.read_attr_string("/", "target_error").find(quantity), std::string::npos);
  }
  // The profile: relative L2 of σ_yy below the force against the accurate run's.
  {
    const auto a = granwave::analysis::read_run((dir / "accurate" / "run.h5").string());
    const auto c = granwave::analysis::read_run((dir / "chosen_profile" / "run.h5").string());
    ASSERT_EQ(a.field.yy.size(), c.field.yy.size());
    double d2 = 0.0, r2 = 0.0;
    for (int iy = a.field.iy_min; iy < 0 && iy < a.field.iy_min + a.field.ny; ++iy)
      for (int ix = a.field.ix_min; ix < a.field.ix_min + a.field.nx; ++ix) {
        const std::size_t k = a.field.index(ix, iy);
        d2 += std::pow(c.field.yy[k] - a.field.yy[k], 2);
        r2 += std::pow(a.field.yy[k], 2);
      }
    EXPECT_LT(std::sqrt(d2 / r2), 0.05);
  }

  // green: realisations added until the ensemble's own standard error in W/y is below 20 %.
  const auto g = run_granwave(dir, "green " + scene + " --quiet --jobs 1 --target-error 0.2 --quantity W --trade " +
                                       table + " --out " + (dir / "green").string(), one);
  ASSERT_EQ(g.code, 0) << g.err;
  const auto an = granwave::h5::File::open((dir / "green" / "analysis.h5").string());
  const std::string achieved = an.read_attr_string("/", "target_achieved_standard_error");
  EXPECT_LT(std::stod(achieved), 0.2) << achieved;
}

// A trade table holds for the scene it was measured on. The committed scenes/default.trade.h5 was
// measured on the default scene (2·10³ N/m, μ = 0.3): asked for the default scene at 20 N/m
// without friction, --target-error must refuse before any work (exit 2), name both keys with the
// table's and the scene's values, and say how to make this scene's table; the default scene
// itself is accepted (the run then stops for want of a packing, after the choice).
TEST(TradeCli, TargetErrorRefusesATableOfAnotherScene) {
  const fs::path dir = granwave::test::fresh_dir("trade_cli", "other_scene");
  const std::string scene = std::string(GRANWAVE_SOURCE_DIR) + "/scenes/default.toml";
  const std::string other = " --set packing.pressure=20 --set run.friction=0";
  for (const char* cmd : {"run", "green"}) {  // run first: without the refusal green would make its ensemble
    const auto r = run_granwave(dir, std::string(cmd) + " " + scene + other + " --target-error 0.05 --quantity W --out " +
                                         (dir / cmd).string());
    ASSERT_NE(r.err.find("was measured on another scene"), std::string::npos) << cmd << ": " << r.err;
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("default.trade.h5"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("packing.pressure: 2000 in the table, 20 in this scene"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("run.friction: 0.3 in the table, 0 in this scene"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("packing.n_grains"), std::string::npos) << "the same N is not a difference: " << r.err;
    EXPECT_NE(r.err.find("granwave trade " + scene + other), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--trade "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / cmd / "realization_0")) << cmd;
  }
  // The default scene matches its table: no refusal; the run fails later, for want of a packing.
  const auto same = run_granwave(dir, "run " + scene + " --target-error 0.05 --out " + (dir / "same").string());
  EXPECT_EQ(same.err.find("another scene"), std::string::npos) << same.err;
  EXPECT_NE(same.err.find("no packing"), std::string::npos) << same.err;
  // --trade-anyway: used with a warning naming the difference, then the same want of a packing.
  const auto anyway = run_granwave(dir, "run " + scene + other + " --target-error 0.05 --trade-anyway --out " +
                                            (dir / "anyway").string());
  EXPECT_NE(anyway.err.find("run.friction: 0.3 in the table, 0 in this scene"), std::string::npos) << anyway.err;
  EXPECT_NE(anyway.err.find("no packing"), std::string::npos) << anyway.err;
}

}  // namespace
