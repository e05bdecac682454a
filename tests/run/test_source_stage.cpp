// The sources of a run (run.source, run.source_pulse; run/stages.cpp): the row of grains, its
// cos profile along x, the Ricker pulse, and what run.h5 says of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "io/h5.h"
#include "run/scene.h"
#include "run/stages.h"
#include "stage_test_util.h"

namespace granwave {
namespace {

const auto* const kScratch = test::remove_scratch_at_exit("source_stage");

/// 300 grains with walls (a 3.3 mm box, l = 2 R_large = 0.22 mm), one probe below the force.
std::string scene_text(const std::string& run_keys) {
  return "name = \"src\"\nseed = 3\n[packing]\nn_grains = 300\n[probes]\npositions = \"0,-2\"\nsnapshot_every = 20\n"
         "snapshot_until = 1.0\n[run]\n" + run_keys;
}

/// Prepares and runs `run_keys` in a fresh folder; returns it.
std::string run_scene(const std::string& name, const std::string& run_keys) {
  return test::prepare_and_run(parse_scene(scene_text(run_keys), "test"), "source_stage", name);
}

using test::max_abs;

// A Ricker pulse on the point force: the dynamic run reaches rest (its equilibrium event) and the
// pulse, whose integral over time vanishes, leaves no static response. What remains is the
// damped motion at the equilibrium check (kinetic energy 1e-8 of its peak, residual force 1e-6 f)
// and the hysteresis of the tangential springs at 1e-6 <f>: measured a few 1e-6 of the transient's
// peak σ_yy (4e-6); asserted 1e-3. A step would leave a static response of the order of the peak.
TEST(SourceStage, RickerPulseEndsAtRestWithNoStaticResponse) {
  const std::string dir = run_scene("ricker", "source_pulse = \"ricker\"\nsource_frequency = 2e5\n");
  const auto f = h5::File::open(dir + "/run.h5");
  EXPECT_EQ(f.read_attr_string("/", "source"), "point");
  EXPECT_EQ(f.read_attr_string("/", "source_pulse"), "ricker");
  EXPECT_EQ(f.read_attr_double("/", "source_frequency_Hz"), 2e5);
  EXPECT_EQ(f.read_attr_double("/", "source_grains"), 1.0);
  const std::vector<double> snap = f.read_doubles("/snapshots/sigma_yy"), fin = f.read_doubles("/static/sigma_yy");
  const double peak = max_abs(snap), rest = max_abs(fin);
  ASSERT_GT(peak, 0.0);
  RecordProperty("final_over_peak", std::to_string(rest / peak));
  EXPECT_LT(rest, 1e-3 * peak);
  bool equilibrium = false;
  for (const std::string& k : f.read_strings("/events/kind")) equilibrium |= k == "equilibrium";
  EXPECT_TRUE(equilibrium);
}

// The static, linear and hybrid methods solve K u = f with the row's whole load: the same final
// field (the linear and hybrid methods load the same solve after their transient; a refined
// direct solve repeats its bits, asserted to 1e-12 of the peak). run.h5 names the row and
// counts its grains.
TEST(SourceStage, StepRowGivesTheSameStaticResponseByEveryMethod) {
  const std::string row = "source = \"row\"\nsource_row = 1.0\nsource_mode = 1\nrecord_time = 2e-5\n";
  const std::string s = run_scene("row_static", row + "method = \"static\"\n");
  const auto fs = h5::File::open(s + "/run.h5");
  EXPECT_EQ(fs.read_attr_string("/", "source"), "row");
  EXPECT_EQ(fs.read_attr_double("/", "source_row_l"), 1.0);
  EXPECT_EQ(fs.read_attr_double("/", "source_mode"), 1.0);
  EXPECT_GE(fs.read_attr_double("/", "source_grains"), 5.0);
  const std::vector<double> ref = fs.read_doubles("/static/sigma_yy");
  const double peak = max_abs(ref);
  ASSERT_GT(peak, 0.0);
  for (const char* method : {"linear", "hybrid"}) {
    const std::string d = run_scene(std::string("row_") + method, row + "method = \"" + method + "\"\n");
    const std::vector<double> fin = h5::File::open(d + "/run.h5").read_doubles("/static/sigma_yy");
    ASSERT_EQ(fin.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_NEAR(fin[i], ref[i], 1e-12 * peak) << method << " cell " << i;
  }
}

}  // namespace
}  // namespace granwave
