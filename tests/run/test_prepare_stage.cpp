// The prepare stage (run/stages.cpp) records the time of each phase of the preparation in
// packing.h5 /stats, in seconds, with its unit.
#include <gtest/gtest.h>

#include <string>

#include "run/scene.h"
#include "run/stages.h"
#include "io/h5.h"
#include "../scratch_dir.h"

namespace granwave {
namespace {

const auto* const kScratch = test::remove_scratch_at_exit("prepare_stage");

// Reference: the phases prepare_packing times (sim/prepare.h). Each is a dataset with units "s",
// non-negative, and together no more than the whole preparation's /stats/wall_seconds.
TEST(PrepareStage, RecordsEachPhaseTimeInStatsWithItsUnit) {
  const auto dir = test::fresh_dir("prepare_stage", "phases").string();
  const Scene scene = granwave::parse_scene("name = \"phases\"\nseed = 2\n[packing]\nn_grains = 200\n", "test");
  stage_prepare(scene, dir, true);
  const auto f = h5::File::open(dir + "/packing.h5");
  double sum = 0.0;
  for (const std::string phase : {"gas", "compress", "servo", "newton"}) {
    const std::string name = "/stats/" + phase + "_seconds";
    ASSERT_TRUE(f.exists(name)) << name;
    EXPECT_EQ(f.read_attr_string(name, "unit"), "s") << name;
    const double t = f.read_scalar(name);
    EXPECT_GE(t, 0.0) << name;
    sum += t;
  }
  EXPECT_GT(f.read_scalar("/stats/newton_seconds"), 0.0);
  EXPECT_LE(sum, f.read_scalar("/stats/wall_seconds"));
  // and the work of each phase, counts (unit "1"): the compression and the Newton always work.
  for (const std::string count : {"compress_fire_steps", "servo_fire_steps", "newton_iterations"}) {
    const std::string name = "/stats/" + count;
    ASSERT_TRUE(f.exists(name)) << name;
    EXPECT_EQ(f.read_attr_string(name, "unit"), "1") << name;
    EXPECT_GE(f.read_scalar(name), 0.0) << name;
  }
  EXPECT_GT(f.read_scalar("/stats/compress_fire_steps"), 0.0);
  EXPECT_GT(f.read_scalar("/stats/newton_iterations"), 0.0);
}

}  // namespace
}  // namespace granwave
