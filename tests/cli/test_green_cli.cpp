// `granwave green` making its realisations side by side (issue 9 §5): --jobs (one process per
// realisation) and mpirun ranks give the realisations and the average of the serial run bit for
// bit; a failed realisation is named with its folder while the others are kept; an interruption
// stops every realisation (exit 130) and a rerun resumes to the same bits; realisations that
// already exist are resumed and averaged.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <thread>

#include "../h5_contents.h"
#include "../scratch_dir.h"
#include "cli/job_split.h"
#include "tests/cli/scene_synthetic_run.h"
#include "tests/shared_folder.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
const auto* kScratch = granwave::test::remove_scratch_at_exit("green_cli");

using granwave::test::same_bits;
using granwave::test::slurp;

using Result = granwave::test::RunResult;
using granwave::test::run_granwave;

// 150 grains, 3 realisations of a short frictional transient (about 400 steps, sampled every 5).
const char* kScene =
    "name = \"green_jobs\"\nseed = 3\n[packing]\nn_grains = 150\n[run]\nmax_time = %s\nresidual_tolerance = "
    "1e-300\n[probes]\npositions = \"0,-1;0,-2\"\nevery = 5\nsnapshot_every = 0\n[analysis]\nrealizations = 3\n";
constexpr int kRealisations = 3;

fs::path scene_file(const fs::path& dir, const char* max_time) {
  char text[512];
  std::snprintf(text, sizeof text, kScene, max_time);
  std::ofstream(dir / "scene.toml") << text;
  return dir / "scene.toml";
}

std::string realisation(const fs::path& out, int k) { return (out / ("realization_" + std::to_string(k))).string(); }

/// The serial ensemble (one process, realisations in turn, one thread), made once per ctest run.
const fs::path& serial() {
  const std::string key = std::string(kScene) + "with max_time = 5e-6, --jobs 1 --threads 1";
  static const fs::path out = granwave::test::shared_folder("green_serial", key, [](const fs::path& d) {
    const Result r = run_granwave(d, "green " + scene_file(d, "5e-6").string() + " --out " + (d / "out").string() +
                                     " --jobs 1 --threads 1 --quiet");
    EXPECT_EQ(r.code, 0) << r.err;
  }) / "out";
  return out;
}

/// Every realisation's run and analysis, and the average, are the serial run's bits. (The
/// packing is in run.h5; packing.h5 holds its wall time too.)
void expect_serial_bits(const fs::path& out) {
  for (int k = 0; k < kRealisations; ++k)
    for (const char* f : {"run.h5", "analysis.h5"})
      EXPECT_TRUE(same_bits(realisation(serial(), k) + "/" + f, realisation(out, k) + "/" + f)) << k << " " << f;
  EXPECT_TRUE(same_bits((serial() / "analysis.h5").string(), (out / "analysis.h5").string()));
}

}  // namespace

TEST(GreenSplit, JobsTimesThreadsFitTheCoresAndUseThem) {
  using granwave::cli::split_cores;
  for (int cores = 1; cores <= 16; ++cores)
    for (int n = 1; n <= 20; ++n) {
      const auto s = split_cores(cores, n, 0, 0);
      EXPECT_GE(s.jobs, 1);
      EXPECT_GE(s.threads, 1);
      EXPECT_LE(s.jobs, n) << "more processes than realisations";
      EXPECT_LE(s.jobs * s.threads, cores) << cores << " cores, " << n << " realisations";
      EXPECT_GT(2 * s.jobs * s.threads, cores) << "more than half the cores idle";
      for (int t = 1; t <= cores; ++t) {  // threads given: as many jobs as fit beside them
        const auto st = split_cores(cores, n, 0, t);
        EXPECT_EQ(st.threads, t);
        EXPECT_LE(st.jobs * t, cores);
        EXPECT_EQ(st.jobs, std::min(n, cores / t));
      }
    }
  EXPECT_EQ(split_cores(2, 20, 1, 0).threads, 2);  // --jobs 1: all cores to the one realisation, as before
  EXPECT_EQ(split_cores(2, 20, 0, 0).jobs, 2);
  EXPECT_EQ(split_cores(2, 20, 0, 0).threads, 1);
  const auto both = split_cores(2, 20, 3, 2);  // both given: as asked (the command warns)
  EXPECT_EQ(both.jobs, 3);
  EXPECT_EQ(both.threads, 2);
  EXPECT_EQ(split_cores(2, 1, 5, 0).jobs, 1);
  // --jobs 100000 started that many processes: capped at 4 x the cores (the command warns).
  EXPECT_EQ(split_cores(2, 100000, 100000, 0).jobs, 8);
  EXPECT_EQ(split_cores(2, 100000, 100000, 1).jobs, 8);
}

TEST(GreenCli, JobsGiveTheSerialRealisationsBitForBit) {
  const fs::path d = granwave::test::fresh_dir("green_cli", "jobs");
  const Result r = run_granwave(d, "green " + scene_file(d, "5e-6").string() + " --out " + (d / "out").string() +
                                   " --jobs 2 --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int k = 0; k < kRealisations; ++k) {
    EXPECT_NE(r.err.find(realisation(d / "out", k)), std::string::npos) << "progress names each folder: " << r.err;
    EXPECT_TRUE(fs::exists(realisation(d / "out", k) + "/green.log"));
  }
  expect_serial_bits(d / "out");
  EXPECT_FALSE(same_bits(realisation(d / "out", 0) + "/run.h5", realisation(d / "out", 1) + "/run.h5"))
      << "two seeds gave the same run: the comparison would not see a difference";
}

TEST(GreenCli, MpiRanksGiveTheSerialRealisationsBitForBit) {
#ifndef GRANWAVE_MPI
  GTEST_SKIP() << "built without MPI";
#endif
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const fs::path d = granwave::test::fresh_dir("green_cli", "mpi");
  // Root in containers and CI; 2 ranks on fewer cores.
  const std::string env =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
      "OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun -n 2";
  const Result r = run_granwave(d, "green " + scene_file(d, "5e-6").string() + " --out " + (d / "out").string() +
                                   " --threads 1", env);
  ASSERT_EQ(r.code, 0) << r.err;
  expect_serial_bits(d / "out");
}

class GreenFailure : public ::testing::TestWithParam<const char*> {};

TEST_P(GreenFailure, IsNamedWithItsFolderAndTheOthersAreKept) {
  const fs::path d = granwave::test::fresh_dir("green_cli", std::string("failure_") + GetParam());
  const fs::path out = d / "out", scene = scene_file(d, "5e-6");
  fs::create_directories(realisation(out, 1));
  std::ofstream(realisation(out, 1) + "/packing.h5") << "not HDF5\n";
  const std::string args = "green " + scene.string() + " --out " + out.string() + " --threads 1 --quiet --jobs ";
  const Result r = run_granwave(d, args + GetParam());
  EXPECT_EQ(r.code, 2) << r.err;  // bad input: the damaged file
  EXPECT_NE(r.err.find(realisation(out, 1) + " failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(realisation(out, 1) + "/packing.h5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "analysis.h5")) << "no average without every realisation";
  for (int k : {0, 2}) EXPECT_TRUE(same_bits(realisation(serial(), k) + "/run.h5", realisation(out, k) + "/run.h5"));

  // Repaired, a rerun makes only realisation 1 and gives the serial ensemble.
  const auto made = fs::last_write_time(realisation(out, 0) + "/run.h5");
  fs::remove(realisation(out, 1) + "/packing.h5");
  const Result again = run_granwave(d, args + GetParam());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(fs::last_write_time(realisation(out, 0) + "/run.h5"), made) << "a finished realisation was made again";
  expect_serial_bits(out);
}

INSTANTIATE_TEST_SUITE_P(InTurnAndSideBySide, GreenFailure, ::testing::Values("1", "2"));

TEST(GreenCli, InterruptedRealisationsResumeToTheSerialBits) {
  const fs::path d = granwave::test::fresh_dir("green_cli", "interrupt");
  const fs::path out = d / "out", scene = scene_file(d, "5e-6");
  const std::string args = "green " + scene.string() + " --out " + out.string() + " --threads 1 --jobs 2 --quiet";
  // Each realisation's run is interrupted at step 200 as SIGINT would (about half way).
  const Result r = run_granwave(d, args + " --test-interrupt-at-step 200");
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_FALSE(fs::exists(out / "analysis.h5"));
  EXPECT_FALSE(fs::exists(realisation(out, 2))) << "no realisation starts after an interruption";
  // The first realisation to reach step 200 stops both; the other may still be preparing then
  // (which of them, and how far the other got, is the race of two processes), so every
  // realisation that had begun its run keeps its state, and at least one had.
  std::vector<int> stopped;
  for (int k : {0, 1})
    if (fs::exists(realisation(out, k) + "/run.interrupted.h5")) {
      EXPECT_TRUE(fs::exists(realisation(out, k) + "/packing.h5"));
      stopped.push_back(k);
    }
  ASSERT_FALSE(stopped.empty()) << "no realisation kept its interrupted run";
  const Result again = run_granwave(d, args);
  ASSERT_EQ(again.code, 0) << again.err;
  for (int k : stopped)
    EXPECT_NE(slurp(realisation(out, k) + "/green.log").find("resuming"), std::string::npos)
        << "realisation " << k << " ran again from the start instead of resuming";
  expect_serial_bits(out);
}

TEST(GreenCli, SigtermStopsEveryRealisationAndKeepsItsState) {
  const fs::path d = granwave::test::fresh_dir("green_cli", "sigterm");
  const fs::path out = d / "out", scene = scene_file(d, "1e-3");  // a run of minutes
  const std::string log = (d / "stderr.txt").string();
  const char* argv[] = {GRANWAVE_BINARY, "green", scene.c_str(), "--out", out.c_str(), "--jobs", "2",
                        "--threads", "1", nullptr};
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&io, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, GRANWAVE_BINARY, &io, nullptr, const_cast<char**>(argv), environ), 0);
  posix_spawn_file_actions_destroy(&io);
  // Wait (not a timing: a bound against a hang) until both realisations run their dynamics.
  auto running = [&](int k) { return slurp(realisation(out, k) + "/green.log").find("run: dt") != std::string::npos; };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (!(running(0) && running(1)) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(running(0) && running(1)) << slurp(log);
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(log);
  // No realisation's process outlives the command.
  for (const auto& p : fs::directory_iterator("/proc")) {
    const std::string cmd = slurp(p.path() / "cmdline");
    EXPECT_EQ(cmd.find(out.string()), std::string::npos) << "still running: " << p.path();
  }
  for (int k : {0, 1}) {
    EXPECT_TRUE(fs::exists(realisation(out, k) + "/packing.h5"));
    EXPECT_TRUE(fs::exists(realisation(out, k) + "/run.interrupted.h5")) << "resumable state of realisation " << k;
    EXPECT_FALSE(fs::exists(realisation(out, k) + "/run.h5"));
  }
}

// green resumes from realisations that already exist (synthetic run.h5 files, so no simulation
// runs here) and averages them; a realisation made with another scene is refused.
TEST(GreenCli, ResumesExistingRealisationsAndAverages) {
  const fs::path dir = granwave::test::fresh_dir("green_cli", "existing");
  std::ofstream(dir / "scene.toml") << "name = \"gtest_green\"\nseed = 5\n[analysis]\nrealizations = 3\n";
  const granwave::Scene base = granwave::load_scene((dir / "scene.toml").string());
  for (int k = 0; k < 3; ++k) {
    granwave::Scene s = base;
    s.seed = base.seed + k;
    fs::create_directories(dir / "out" / ("realization_" + std::to_string(k)));
    granwave::test::synthetic_run(dir / "out" / ("realization_" + std::to_string(k)) / "run.h5", s, 1e-3, 100 + k);
  }
  ASSERT_EQ(run_granwave(dir, "green " + (dir / "scene.toml").string() + " --out " + (dir / "out").string() + " --quiet").code, 0);
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(fs::exists(dir / "out" / ("realization_" + std::to_string(k)) / "summary.json")) << k;
  const std::string json = slurp(dir / "out" / "summary.json");
  ASSERT_TRUE(nlohmann::json::accept(json));  // one JSON value (NaN or inf would not be)
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j.at("kind"), "ensemble");
  EXPECT_EQ(j.at("ensemble").at("realizations"), 3);
  EXPECT_EQ(j.at("ensemble").at("seeds"), nlohmann::json({5, 6, 7}));
  EXPECT_EQ(j.at("fits").at("weighted"), true);
  EXPECT_EQ(j.at("elastic").at("follows"), "strip");
  EXPECT_NE(slurp(dir / "out" / "report.md").find("ensemble of 3 realisations"), std::string::npos);

  // A realisation made with another scene is refused rather than mixed in.
  granwave::Scene other = base;
  other.seed = 99;
  granwave::test::synthetic_run(dir / "out" / "realization_1" / "run.h5", other, 1e-3, 1);
  EXPECT_EQ(run_granwave(dir, "green " + (dir / "scene.toml").string() + " --out " + (dir / "out").string() + " --quiet").code, 2);
  EXPECT_EQ(run_granwave(dir, "green " + (dir / "scene.toml").string() + " --realizations 0").code, 2);
}
