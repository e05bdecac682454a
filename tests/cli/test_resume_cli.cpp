// `granwave run --resume` through the real executable (issue 8 §4): a run interrupted at a
// random step, or killed after a checkpoint, and resumed, gives the same bits as the run that
// was never interrupted; a resume that cannot be right is refused.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "../h5_contents.h"
#include "../scratch_dir.h"
#include "tests/shared_folder.h"
#include "io/h5.h"

namespace {

namespace fs = std::filesystem;
const auto* kScratch = granwave::test::remove_scratch_at_exit("resume_cli");

using granwave::test::same_bits;
using granwave::test::slurp;

using Result = granwave::test::RunResult;
using granwave::test::run_granwave;

// 300 grains, frictional, sampled every 3 steps with snapshots and the wave field every 4, until
// max_time (about 750 steps); a residual tolerance of 1e-300 so no early equilibrium ends it.
const char* kScene =
    "name = \"resume\"\nseed = 3\n[packing]\nn_grains = 300\n"
    "[run]\nmax_time = 1e-5\nresidual_tolerance = 1e-300\ncheckpoint_every = %s\n"
    "[probes]\npositions = \"0,-1;0,-2;1,-3\"\nevery = 3\nsnapshot_every = 20\nwave_every = 4\n";

struct Folders {
  fs::path a, b, scene;
  long steps = 0;
};

/// Prepares the packing and the uninterrupted run A.
Folders reference_run(const std::string& name, const std::string& checkpoint_every) {
  Folders f;
  f.a = granwave::test::fresh_dir("resume_cli", name + "_a");
  f.b = granwave::test::fresh_dir("resume_cli", name + "_b");
  f.scene = f.a / "scene.toml";
  char text[512];
  std::snprintf(text, sizeof text, kScene, checkpoint_every.c_str());
  std::ofstream(f.scene) << text;
  fs::copy_file(granwave::test::shared_packing(text) / "packing.h5", f.a / "packing.h5");
  const Result r = run_granwave(f.a, "run " + f.scene.string() + " --out " + f.a.string());
  EXPECT_EQ(r.code, 0) << r.err;
  const auto a = granwave::h5::File::open((f.a / "run.h5").string());
  for (double s : a.read_doubles("/events/step")) f.steps = std::max(f.steps, static_cast<long>(s));
  EXPECT_GT(a.shape("/wavefield/values").at(0), 100u) << "the wave field is among the series resumed";
  return f;
}

long random_step(long steps, unsigned seed) {
  std::mt19937 rng(seed);
  const long k = std::uniform_int_distribution<long>(2, steps - 1)(rng);
  std::printf("interrupt at step %ld of %ld (seed %u)\n", k, steps, seed);
  return k;
}

TEST(ResumeCli, InterruptedAtARandomStepAndResumedGivesTheSameBits) {
  const Folders f = reference_run("interrupt", "0");
  ASSERT_GT(f.steps, 10);
  const long k = random_step(f.steps, 20261216);
  const std::string run_b = "run " + f.scene.string() + " --out " + f.b.string() + " --packing " + (f.a / "packing.h5").string();
  Result r = run_granwave(f.b, run_b + " --test-interrupt-at-step " + std::to_string(k));
  ASSERT_EQ(r.code, 130) << r.err;
  ASSERT_TRUE(fs::exists(f.b / "run.interrupted.h5"));
  r = run_granwave(f.b, run_b + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(same_bits((f.a / "run.h5").string(), (f.b / "run.h5").string()));
  EXPECT_TRUE(slurp(f.a / "events.jsonl") == slurp(f.b / "events.jsonl"));
  EXPECT_FALSE(fs::exists(f.b / "run.interrupted.h5")) << "a completed resume supersedes its source";
}

// Killed (SIGKILL: no chance to write anything) after checkpoints every step: the resume
// continues from the checkpoint and still gives the bits of the uninterrupted run.
TEST(ResumeCli, KilledAndResumedFromTheCheckpointGivesTheSameBits) {
  const Folders f = reference_run("checkpoint", "1e-9");
  ASSERT_GT(f.steps, 10);
  const long k = random_step(f.steps, 8);
  const std::string run_b = "run " + f.scene.string() + " --out " + f.b.string() + " --packing " + (f.a / "packing.h5").string();
  Result r = run_granwave(f.b, run_b + " --test-interrupt-at-step " + std::to_string(k) + ",kill");
  ASSERT_TRUE(r.code == 128 + SIGKILL || r.code == 1000 + SIGKILL) << r.code << " " << r.err;  // via sh or not
  ASSERT_TRUE(fs::exists(f.b / "run.checkpoint.h5"));
  ASSERT_FALSE(fs::exists(f.b / "run.interrupted.h5"));
  r = run_granwave(f.b, run_b + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("removing " + (f.b / "run.h5.").string()), std::string::npos)
      << "the killed run's leftover is named: " << r.err;
  EXPECT_TRUE(same_bits((f.a / "run.h5").string(), (f.b / "run.h5").string()));
  EXPECT_FALSE(fs::exists(f.b / "run.checkpoint.h5"));
}

TEST(ResumeCli, NothingToResumeOrAnotherSceneOrPackingIsRefused) {
  const Folders f = reference_run("refuse", "0");
  // Nothing to resume: a folder with a complete run only.
  Result r = run_granwave(f.a, "run " + f.scene.string() + " --out " + f.a.string() + " --resume");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("nothing to resume"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(f.a.string()), std::string::npos) << r.err;
  // An interrupted run, then a resume with another scene, and one on another packing.
  const std::string pk = (f.a / "packing.h5").string();
  const std::string run_b = "run " + f.scene.string() + " --out " + f.b.string();
  r = run_granwave(f.b, run_b + " --packing " + pk + " --test-interrupt-at-step 50");
  ASSERT_EQ(r.code, 130) << r.err;
  const std::string before = slurp(f.b / "run.interrupted.h5");
  r = run_granwave(f.b, run_b + " --packing " + pk + " --resume --set run.friction=0.2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("run.interrupted.h5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("another resolved scene"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("key 'run.friction' = 0.3 there, 0.2 now"), std::string::npos) << "names the key: " << r.err;
  const fs::path other = granwave::test::fresh_dir("resume_cli", "refuse_other");
  ASSERT_EQ(run_granwave(other, "prepare " + f.scene.string() + " --out " + other.string() + " --set seed=4").code, 0);
  r = run_granwave(f.b, run_b + " --packing " + (other / "packing.h5").string() + " --resume");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("another packing"), std::string::npos) << r.err;
  EXPECT_TRUE(slurp(f.b / "run.interrupted.h5") == before) << "a refused resume changes nothing";
  EXPECT_FALSE(fs::exists(f.b / "run.h5"));
  // Keys that do not shape the run may differ (--set threads as --threads does): it resumes.
  r = run_granwave(f.b, run_b + " --packing " + pk +
                            " --resume --set render.width=512 --set analysis.elastic_nu=0.3 --set threads=1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(f.b / "run.h5"));
}

}  // namespace
