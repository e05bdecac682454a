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
#include "../scratch_dir.h"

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
  const std::string dir = test::fresh_dir("source_stage", name).string();
  const Scene scene = parse_scene(scene_text(run_keys), "test");
  stage_prepare(scene, dir, true);
  stage_run(scene, dir + "/packing.h5", dir, true);
  return dir;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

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

}  // namespace
}  // namespace granwave
