// The run stage (cli/cmd_run.cpp) wires every physics key of the scene into the engine.
#include <gtest/gtest.h>

#include <algorithm>

#include "cli/scene.h"
#include "cli/stages.h"
#include "probes/h5.h"
#include "../scratch_dir.h"

namespace granwave {
namespace {

const auto* const kScratch = test::remove_scratch_at_exit("run_stage");

/// Kinetic energy at the end of a run over its maximum, with global damping off.
double final_kinetic_fraction(double dashpot) {
  const auto dir = test::fresh_dir("run_stage", "dashpot_" + std::to_string(dashpot)).string();
  const Scene scene = cli::parse_scene("name = \"dashpot\"\nseed = 3\n[packing]\nn_grains = 200\n"
                                  "[probes]\npositions = \"0,-1\"\n[run]\ndamping = 0.0\ndamping_rot = 0.0\nmax_time = 2e-5\nforce_amplitude = 1e-4\n",
                                  "test", {"run.normal_dashpot=" + std::to_string(dashpot)});
  cli::stage_prepare(scene, dir, true);
  cli::stage_run(scene, dir + "/packing.h5", dir, true);
  const auto f = h5::File::open(dir + "/run.h5");
  const std::vector<double> ke = f.read_doubles("/probes/kinetic_energy");
  EXPECT_GT(ke.size(), 10u);
  return ke.back() / *std::max_element(ke.begin(), ke.end());
}

// Reference: without global damping the response conserves energy, so its kinetic energy keeps
// oscillating at a fair fraction of its maximum; a contact dashpot at 0.3 of critical damps a mode
// of frequency ω at ~0.3 ω²/ω_c (ω_c ~ 1e7 rad/s the contact frequency), so even the box's slow
// modes (ω ~ 1e6 rad/s) lose a factor well beyond 20 in energy over the 20 µs run. Before, the key
// was validated but reached no engine, and both runs were the same.
TEST(RunStage, NormalDashpotDissipatesTheResponse) {
  const double without = final_kinetic_fraction(0.0), with = final_kinetic_fraction(0.3);
  EXPECT_GT(without, 0.05);
  EXPECT_LT(with, 0.05 * without);
}

// One definition of a contact and of ⟨f⟩: /stats counts and averages exactly the pairs of
// /contacts, and run scales its force by that same ⟨f⟩. Before, /stats came from the periodic
// cell before the walls were frozen (its wall–wall pairs included): 5378 against 5197 contacts
// on the default scene.
TEST(RunStage, StatsContactsAndRunForceShareOneMeanForce) {
  const auto dir = test::fresh_dir("run_stage", "mean_force").string();
  const Scene scene = cli::parse_scene("name = \"meanf\"\nseed = 2\n[packing]\nn_grains = 200\n"
                                       "[probes]\npositions = \"0,-1\"\n[run]\nmethod = \"static\"\n", "test");
  cli::stage_prepare(scene, dir, true);
  const auto pk = h5::File::open(dir + "/packing.h5");
  const std::vector<double> fn = pk.read_doubles("/contacts/fn");
  ASSERT_FALSE(fn.empty());
  double sum = 0.0;
  for (double f : fn) sum += f;
  EXPECT_EQ(pk.read_scalar("/stats/contacts"), static_cast<double>(fn.size()));
  EXPECT_NEAR(pk.read_scalar("/stats/mean_force"), sum / fn.size(), 1e-14 * sum / fn.size());
  cli::stage_run(scene, dir + "/packing.h5", dir, true);
  const auto run = h5::File::open(dir + "/run.h5");
  EXPECT_NEAR(run.read_attr_double("/", "mean_force_N"), sum / fn.size(), 1e-14 * sum / fn.size());
}

}  // namespace
}  // namespace granwave
