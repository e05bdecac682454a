// `granwave run` through the real executable: a complete run file, and an interrupted run that
// exits 130 and leaves a readable file that does not look complete (DESIGN §1, §6).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "../scratch_dir.h"
#include "tests/shared_folder.h"
#include "io/h5.h"

namespace {

namespace fs = std::filesystem;

/// Whether `dir` holds a temporary file of `name` (name.<pid>-<hex>.tmp, io::temporary_name).
bool has_temporary(const std::string& dir, const std::string& name) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(name + ".", 0) == 0 && f.size() > 4 && f.compare(f.size() - 4, 4, ".tmp") == 0) return true;
  }
  return false;
}

std::string tmp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("granwave_run_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string scene_text(const std::string& extra) {
  return "name = \"tiny\"\nseed = 3\n[packing]\nn_grains = 300\n[probes]\npositions = \"0,-1;0,-2\"\n" + extra;
}

std::string write_scene(const std::string& dir, const std::string& extra) {
  const std::string path = dir + "/scene.toml";
  std::ofstream(path) << scene_text(extra);
  return path;
}

/// The packing of the scene without extras, prepared once per ctest run.
std::string shared_packing() {
  static const std::string packing = (granwave::test::shared_packing(scene_text("")) / "packing.h5").string();
  return packing;
}

int run(const std::string& cmd) {
  const int st = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// A short run on a tiny packing records probes, events and the static field.
TEST(RunCli, RecordsACompleteRunFile) {
  const std::string dir = tmp_dir("complete");
  const std::string scene = write_scene(dir, "[run]\nmax_time = 2e-5\n");
  ASSERT_EQ(run(std::string(GRANWAVE_BINARY) + " prepare " + scene + " --out " + dir), 0);
  ASSERT_EQ(run(std::string(GRANWAVE_BINARY) + " run " + scene + " --out " + dir), 0);
  auto f = granwave::h5::File::open(dir + "/run.h5");
  EXPECT_EQ(f.read_attr_string("/", "status"), "complete");
  EXPECT_EQ(f.read_attr_string("/probes/sigma_yy", "unit"), "N/m");
  const auto t = f.read_doubles("/probes/time");
  const auto s = f.read_doubles("/probes/sigma_yy");
  EXPECT_GT(t.size(), 10u);
  EXPECT_EQ(s.size(), 2 * t.size());
  EXPECT_FALSE(f.read_strings("/events/kind").empty());
  EXPECT_TRUE(fs::exists(dir + "/events.jsonl"));
  EXPECT_FALSE(has_temporary(dir, "run.h5"));
  fs::remove_all(dir);
}

// Ctrl-C: exit code 130, the recorded part kept in run.interrupted.h5 (readable, status says
// so), and no run.h5 that would look complete.
TEST(RunCli, InterruptedRunExits130AndKeepsAReadableFile) {
  const std::string dir = tmp_dir("sigint");
  const std::string scene = write_scene(dir, "[run]\nmax_time = 1.0\nresidual_tolerance = 1e-300\n");
  ASSERT_EQ(run(std::string(GRANWAVE_BINARY) + " prepare " + scene + " --out " + dir), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(GRANWAVE_BINARY, GRANWAVE_BINARY, "run", scene.c_str(), "--out", dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run has started recording, then interrupt it.
  for (int i = 0; i < 300 && !has_temporary(dir, "run.h5"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  EXPECT_FALSE(fs::exists(dir + "/run.h5"));
  ASSERT_TRUE(fs::exists(dir + "/run.interrupted.h5"));
  auto f = granwave::h5::File::open(dir + "/run.interrupted.h5");
  EXPECT_EQ(f.read_attr_string("/", "status"), "interrupted");
  EXPECT_GT(f.read_doubles("/probes/time").size(), 1u);
  fs::remove_all(dir);
}

// A run without a packing is bad input: exit 2, no output file.
TEST(RunCli, MissingPackingIsBadInput) {
  const std::string dir = tmp_dir("nopacking");
  const std::string scene = write_scene(dir, "");
  EXPECT_EQ(run(std::string(GRANWAVE_BINARY) + " run " + scene + " --out " + dir), 2);
  EXPECT_FALSE(fs::exists(dir + "/run.h5"));
  fs::remove_all(dir);
}

}  // namespace

namespace {
// A force of 1e3 <f> drives the grain through its neighbours: the run stops with exit code 3,
// a message, and a diagnostic file that does not look complete. (A timestep past the Verlet
// limit is refused before any step: test_bad_input_cli.cpp.)
TEST(RunCli, UnstableRunExits3WithADiagnosticFile) {
  const std::string dir = tmp_dir("unstable");
  const std::string scene = write_scene(dir, "[run]\nforce_amplitude = 1e3\n");
  ASSERT_EQ(run(std::string(GRANWAVE_BINARY) + " prepare " + scene + " --out " + dir), 0);
  EXPECT_EQ(run(std::string(GRANWAVE_BINARY) + " run " + scene + " --out " + dir), 3);
  EXPECT_FALSE(fs::exists(dir + "/run.h5"));
  ASSERT_TRUE(fs::exists(dir + "/run.unstable.h5"));
  auto f = granwave::h5::File::open(dir + "/run.unstable.h5");
  EXPECT_EQ(f.read_attr_string("/", "status"), "unstable");
  const auto kinds = f.read_strings("/events/kind");
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "unstable"), kinds.end());
  // /static/dfn and dft are per reference contact even though the grains left their pair list
  // (before, they followed the current list: a shape that render and export refused).
  const std::size_t contacts = f.read_ints("/reference/contact_i").size();
  EXPECT_EQ(f.read_doubles("/static/dfn").size(), contacts);
  EXPECT_EQ(f.read_doubles("/static/dft").size(), contacts);
  const std::string unstable = dir + "/run.unstable.h5";
  EXPECT_EQ(run(std::string(GRANWAVE_BINARY) + " render " + unstable + " --size 128x128 --quiet --out " + dir + "/pictures"), 0);
  EXPECT_EQ(run(std::string(GRANWAVE_BINARY) + " export " + unstable + " --format csv --out " + dir + "/unstable.csv"), 0);
  EXPECT_GT(fs::file_size(dir + "/unstable.csv"), 0u);
  fs::remove_all(dir);
}
}  // namespace

// ---- Never lose a result (issue 8 §3) ----
namespace {

using granwave::test::slurp;

struct Child {
  pid_t pid = -1;
  std::string err_file;
};

/// Starts `granwave <args>` with stderr to `err_file`; `fsize_limit` > 0 sets RLIMIT_FSIZE [bytes]
/// in the child (SIGXFSZ ignored, so a write past it fails with EFBIG as on a full disk).
Child spawn(const std::vector<std::string>& args, const std::string& err_file, rlim_t fsize_limit = 0) {
  Child c;
  c.err_file = err_file;
  c.pid = fork();
  if (c.pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen(err_file.c_str(), "w", stderr);
    if (fsize_limit > 0) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit lim{fsize_limit, fsize_limit};
      setrlimit(RLIMIT_FSIZE, &lim);
    }
    std::vector<char*> argv{const_cast<char*>(GRANWAVE_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(GRANWAVE_BINARY, argv.data());
    _exit(127);
  }
  return c;
}

int decode(int st) { return WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0); }

int wait_exit(const Child& c) {
  int st = 0;
  waitpid(c.pid, &st, 0);
  return decode(st);
}

/// The exit code, or -1 (and the child killed) if it is still running after `limit`; `took` is
/// the wait [s].
int wait_exit_within(const Child& c, std::chrono::seconds limit, double& took) {
  const auto t0 = std::chrono::steady_clock::now();
  int st = 0;
  pid_t done = 0;
  while ((done = waitpid(c.pid, &st, WNOHANG)) == 0 && std::chrono::steady_clock::now() - t0 < limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (done != 0) return decode(st);
  kill(c.pid, SIGKILL);
  waitpid(c.pid, &st, 0);
  return -1;
}

/// A folder with a packing and a complete run (run.h5, events.jsonl) in it. The packing is
/// shared and copied.
std::string complete_run(const std::string& name) {
  const std::string dir = tmp_dir(name);
  const std::string scene = write_scene(dir, "[run]\nmax_time = 2e-5\n");
  fs::copy_file(shared_packing(), dir + "/packing.h5");
  EXPECT_EQ(run(std::string(GRANWAVE_BINARY) + " run " + scene + " --out " + dir), 0);
  return dir;
}

class RerunSignal : public ::testing::TestWithParam<int> {};

// A rerun into a folder holding a complete run, with probes sampled so rarely (probes.every =
// 200000) that the old code never looked at the flag, is stopped by SIGINT or SIGTERM: exit 130
// soon after the signal (well within the bound; the step here takes microseconds), the partial
// run in run.interrupted.h5 and events.interrupted.jsonl, and the complete run.h5 and
// events.jsonl byte for byte as they were.
TEST_P(RerunSignal, InterruptedRerunKeepsTheCompleteRun) {
  const int sig = GetParam();
  const std::string dir = complete_run(sig == SIGINT ? "rerun_int" : "rerun_term");
  const std::string scene = dir + "/scene.toml";
  const std::string old_run = slurp(dir + "/run.h5"), old_events = slurp(dir + "/events.jsonl");
  ASSERT_FALSE(old_run.empty());
  const Child c = spawn({"run", scene, "--out", dir, "--set", "run.max_time=1.0", "--set",
                         "run.residual_tolerance=1e-300", "--set", "probes.every=200000"},
                        dir + "/stderr.txt");
  ASSERT_GT(c.pid, 0);
  for (int i = 0; i < 600 && !has_temporary(dir, "run.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  kill(c.pid, sig);
  // A bound far above the 0.2 s asked for, so a loaded machine does not make the test flaky, but
  // far below the hours the old code ran on (it never looked at the flag with these settings).
  double latency = 0.0;
  const int code = wait_exit_within(c, std::chrono::seconds(10), latency);
  ASSERT_NE(code, -1) << "the run ignored the signal for 10 s";
  RecordProperty("signal_to_exit_s", std::to_string(latency));
  std::printf("signal %d -> exit in %.3f s\n", sig, latency);
  EXPECT_EQ(code, 130) << slurp(c.err_file);
  EXPECT_TRUE(slurp(dir + "/run.h5") == old_run) << "the complete run.h5 was replaced or damaged";
  EXPECT_TRUE(slurp(dir + "/events.jsonl") == old_events);
  EXPECT_TRUE(fs::exists(dir + "/events.interrupted.jsonl"));
  EXPECT_FALSE(has_temporary(dir, "run.h5"));
  auto f = granwave::h5::File::open(dir + "/run.interrupted.h5");
  EXPECT_EQ(f.read_attr_string("/", "status"), "interrupted");
  EXPECT_GE(f.read_doubles("/probes/time").size(), 1u);
  fs::remove_all(dir);
}
INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, RerunSignal, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return info.param == SIGINT ? "SIGINT" : "SIGTERM"; });

/// A folder with a scene and a copy of the shared packing.
std::string packed_folder(const std::string& name) {
  const std::string dir = tmp_dir(name);
  write_scene(dir, "[run]\nmax_time = 2e-5\n");
  fs::copy_file(shared_packing(), dir + "/packing.h5");
  return dir;
}

class SlowSetupLoop : public ::testing::TestWithParam<const char*> {};

// The loops a run makes before its first step poll the flag too: the pair-list build (inside an
// OpenMP region, where an exception cannot leave: every thread skips the rest, the throw follows)
// and the reference stress field. GRANWAVE_TEST_SLOW_LOOP makes the named loop sleep 100 ms per
// grain or contact, so on one thread it lasts 30 s (300 grains) or about 60 s (the contacts) on
// any machine: the signal, sent once the loop announces itself, lands inside it. Exit 130 within
// 5 s of it (one iteration is 0.1 s; the rest is process exit on a loaded machine); the old loops
// ran to their end first.
TEST_P(SlowSetupLoop, SigtermInsideASetupLoopExits130Soon) {
  const std::string loop = GetParam();
  const std::string dir = packed_folder("slow_" + loop);
  setenv("GRANWAVE_TEST_SLOW_LOOP", loop.c_str(), 1);
  const Child c = spawn({"run", dir + "/scene.toml", "--out", dir, "--threads", "1"}, dir + "/stderr.txt");
  unsetenv("GRANWAVE_TEST_SLOW_LOOP");
  ASSERT_GT(c.pid, 0);
  bool inside = false;
  for (int i = 0; i < 3000 && !inside; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    inside = slurp(c.err_file).find("slowing " + loop) != std::string::npos;
  }
  ASSERT_TRUE(inside) << slurp(c.err_file);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(c.pid, SIGTERM);
  double took = 0.0;
  const int code = wait_exit_within(c, std::chrono::seconds(5), took);
  ASSERT_NE(code, -1) << "the run went on for 5 s after SIGTERM inside " << loop;
  std::printf("SIGTERM inside %s -> exit in %.3f s\n", loop.c_str(), took);
  EXPECT_EQ(code, 130) << slurp(c.err_file);
  EXPECT_FALSE(fs::exists(dir + "/run.h5"));
  EXPECT_FALSE(has_temporary(dir, "run.h5"));
  fs::remove_all(dir);
}
INSTANTIATE_TEST_SUITE_P(PairListAndReferenceStress, SlowSetupLoop, ::testing::Values("neighbor_list", "reference_stress"),
                         [](const auto& info) { return std::string(info.param); });

// elastic polls the flag once per Fourier mode: 5e7 modes at 100 depths (minutes of work) stop
// within 5 s of SIGTERM, with exit 130 and no elastic.csv.
TEST(RunCli, ElasticStopsOnSigterm) {
  const std::string dir = tmp_dir("elastic_term");
  const Child c = spawn({"elastic", "--height", "100", "--width", "10", "--step", "1", "--modes", "50000000", "--out", dir},
                        dir + "/stderr.txt");
  ASSERT_GT(c.pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(c.pid, SIGTERM);
  double took = 0.0;
  const int code = wait_exit_within(c, std::chrono::seconds(5), took);
  ASSERT_NE(code, -1) << "elastic went on for 5 s after SIGTERM";
  std::printf("SIGTERM -> exit in %.3f s\n", took);
  EXPECT_EQ(code, 130) << slurp(c.err_file);
  EXPECT_FALSE(fs::exists(dir + "/elastic.csv"));
  fs::remove_all(dir);
}

// prepare polls the flag in its FIRE loop too: SIGTERM during a preparation that would take far
// longer gives exit 130 and no packing.h5.
TEST(RunCli, PrepareStopsOnSigterm) {
  const std::string dir = tmp_dir("prepare_term");
  const Child c = spawn({"prepare", write_scene(dir, ""), "--out", dir, "--set", "packing.n_grains=20000"},
                        dir + "/stderr.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(c.pid, SIGTERM);
  double took = 0.0;
  EXPECT_EQ(wait_exit_within(c, std::chrono::seconds(10), took), 130) << slurp(c.err_file);
  std::printf("SIGTERM -> exit in %.3f s\n", took);
  EXPECT_FALSE(fs::exists(dir + "/packing.h5"));
  fs::remove_all(dir);
}

// An unstable rerun (exit 3) leaves the complete run.h5 and events.jsonl as they were.
TEST(RunCli, UnstableRerunKeepsTheCompleteRun) {
  const std::string dir = complete_run("rerun_unstable");
  const std::string old_run = slurp(dir + "/run.h5"), old_events = slurp(dir + "/events.jsonl");
  EXPECT_EQ(run(std::string(GRANWAVE_BINARY) + " run " + dir + "/scene.toml --out " + dir + " --set run.force_amplitude=1e3"), 3);
  EXPECT_TRUE(slurp(dir + "/run.h5") == old_run);
  EXPECT_TRUE(slurp(dir + "/events.jsonl") == old_events);
  EXPECT_TRUE(fs::exists(dir + "/run.unstable.h5"));
  EXPECT_TRUE(fs::exists(dir + "/events.unstable.jsonl"));
  fs::remove_all(dir);
}

// SIGKILL leaves run.h5.tmp: the next run names it on stderr and removes it.
TEST(RunCli, LeftoverTemporaryFileIsNamedAndRemoved) {
  const std::string dir = complete_run("stale_tmp");
  std::ofstream(dir + "/run.h5.tmp") << "half a file from a killed run";
  const Child c = spawn({"run", dir + "/scene.toml", "--out", dir}, dir + "/stderr.txt");
  EXPECT_EQ(wait_exit(c), 0);
  const std::string err = slurp(c.err_file);
  EXPECT_NE(err.find(dir + "/run.h5.tmp"), std::string::npos) << err;
  EXPECT_FALSE(has_temporary(dir, "run.h5"));
  fs::remove_all(dir);
}

// A full disk, for real: a file size limit below the size of the run file makes a write fail
// (EFBIG) midway. Exit 4, a message naming the file and the cause, no crash in HDF5's shutdown,
// no temporary file left, and the earlier complete run.h5 untouched.
TEST(RunCli, WriteFailureIsAnIoErrorThatKeepsTheEarlierRun) {
  const std::string dir = complete_run("efbig");
  const std::string old_run = slurp(dir + "/run.h5");
  const Child c = spawn({"run", dir + "/scene.toml", "--out", dir}, dir + "/stderr.txt", old_run.size() / 2);
  const int code = wait_exit(c);
  const std::string err = slurp(c.err_file);
  EXPECT_EQ(code, 4) << err;
  EXPECT_NE(err.find(dir + "/run.h5."), std::string::npos) << err;
  EXPECT_NE(err.find(std::strerror(EFBIG)), std::string::npos) << err;
  EXPECT_EQ(err.find("internal error"), std::string::npos) << err;
  EXPECT_TRUE(slurp(dir + "/run.h5") == old_run);
  EXPECT_FALSE(has_temporary(dir, "run.h5"));
  fs::remove_all(dir);
}

// The same on a really full disk where that can be made (root: a 64 KiB tmpfs): ENOSPC.
TEST(RunCli, FullDiskIsAnIoError) {
  const std::string dir = complete_run("enospc");
  const std::string disk = dir + "/disk";
  fs::create_directories(disk);
  if (std::system(("mount -t tmpfs -o size=64k tmpfs " + disk + " > /dev/null 2>&1").c_str()) != 0) {
    fs::remove_all(dir);
    GTEST_SKIP() << "cannot mount a tmpfs here (not root?); the file size limit test covers the same path";
  }
  const Child c = spawn({"run", dir + "/scene.toml", "--out", disk, "--packing", dir + "/packing.h5"}, dir + "/stderr.txt");
  const int code = wait_exit(c);
  const std::string err = slurp(c.err_file);
  const bool left = fs::exists(disk + "/run.h5") || has_temporary(disk, "run.h5");
  std::system(("umount " + disk).c_str());
  EXPECT_EQ(code, 4) << err;
  EXPECT_NE(err.find(disk + "/run.h5."), std::string::npos) << err;
  EXPECT_NE(err.find(std::strerror(ENOSPC)), std::string::npos) << err;
  EXPECT_FALSE(left);
  fs::remove_all(dir);
}

/// Flips one bit in every occurrence of the bytes of `value` in the file; returns how many.
int damage(const std::string& path, double value) {
  std::string bytes = slurp(path);
  const std::string needle(reinterpret_cast<const char*>(&value), sizeof value);
  int n = 0;
  for (auto at = bytes.find(needle); at != std::string::npos; at = bytes.find(needle, at + 1), ++n) bytes[at + 4] ^= 0x08;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return n;
}

// Silent corruption: a flipped bit in a run file's samples, or in a packing's positions, is
// refused by the dataset checksum (exit 2, the file named) instead of being analysed or run.
TEST(RunCli, DamagedFilesAreRefused) {
  const std::string dir = complete_run("damaged");
  double s_last = 0.0, x7 = 0.0;
  {
    auto f = granwave::h5::File::open(dir + "/run.h5");
    s_last = f.read_doubles("/probes/sigma_yy").back();
    auto p = granwave::h5::File::open(dir + "/packing.h5");
    x7 = p.read_doubles("/grains/x")[7];
  }
  ASSERT_GE(damage(dir + "/run.h5", s_last), 1);
  Child c = spawn({"analyze", dir + "/run.h5", "--out", dir + "/analysis"}, dir + "/stderr.txt");
  EXPECT_EQ(wait_exit(c), 2) << slurp(c.err_file);
  EXPECT_NE(slurp(c.err_file).find(dir + "/run.h5"), std::string::npos) << slurp(c.err_file);
  ASSERT_GE(damage(dir + "/packing.h5", x7), 1);
  c = spawn({"run", dir + "/scene.toml", "--out", dir}, dir + "/stderr.txt");
  EXPECT_EQ(wait_exit(c), 2) << slurp(c.err_file);
  EXPECT_NE(slurp(c.err_file).find(dir + "/packing.h5"), std::string::npos) << slurp(c.err_file);
  fs::remove_all(dir);
}

}  // namespace

// Two runs into one folder: the second is refused (exit 2, naming the folder) while the first
// holds the folder's lock, instead of taking the first one's run.h5.tmp for a leftover of a
// killed run and deleting it; the first then completes as if alone.
TEST(RunCli, SecondRunIntoTheSameFolderIsRefused) {
  const std::string dir = complete_run("two_runs");
  const std::string scene = dir + "/scene.toml";
  const Child first = spawn({"run", scene, "--out", dir, "--set", "run.max_time=1e-3", "--set",
                             "run.residual_tolerance=1e-300", "--quiet"},
                            dir + "/first.txt");
  for (int i = 0; i < 600 && !has_temporary(dir, "run.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(has_temporary(dir, "run.h5"));
  const Child second = spawn({"run", scene, "--out", dir, "--quiet"}, dir + "/second.txt");
  EXPECT_EQ(wait_exit(second), 2);
  EXPECT_NE(slurp(dir + "/second.txt").find(dir + ": another granwave (pid " + std::to_string(first.pid) +
                                            ") is writing to this folder"),
            std::string::npos)
      << slurp(dir + "/second.txt");
  EXPECT_TRUE(has_temporary(dir, "run.h5"));  // the first run's file is untouched
  EXPECT_EQ(wait_exit(first), 0) << slurp(dir + "/first.txt");
  EXPECT_TRUE(fs::exists(dir + "/.granwave.lock"));  // never removed: every run locks the same file
  fs::remove_all(dir);
}

namespace {

/// Runs `cmd`; its stdout and stderr together.
std::string output_of(const std::string& cmd, const std::string& dir) {
  const std::string out = dir + "/output.txt";
  std::system((cmd + " > " + out + " 2>&1").c_str());
  std::ifstream in(out);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The `wrote` line names every file a complete run writes, and each of them exists: run.h5, the
// run.xdmf beside it and events.jsonl, for the transient and for the static solve alike.
TEST(RunCli, WroteLineNamesEveryFileOfTheRun) {
  for (const char* extra : {"[run]\nmax_time = 2e-5\n", "[run]\nmethod = \"static\"\n"}) {
    const std::string dir = tmp_dir("wrote");
    const std::string scene = write_scene(dir, extra);
    const std::string text = output_of(std::string(GRANWAVE_BINARY) + " run " + scene + " --packing " +
                                           shared_packing() + " --out " + dir + " --threads 1", dir);
    const auto at = text.find("wrote ");
    ASSERT_NE(at, std::string::npos) << text;
    const std::string line = text.substr(at, text.find('\n', at) - at);
    for (const char* f : {"/run.h5", "/run.xdmf", "/events.jsonl"}) {
      EXPECT_NE(line.find(dir + f), std::string::npos) << extra << line;
      EXPECT_TRUE(fs::exists(dir + f)) << extra << f;
    }
    fs::remove_all(dir);
  }
}

// Each Newton stage line counts the iterations of all its passes: over the stage lines they add up
// to the summary's count. (Seed 1 of 600 grains releases single contacts after a first converged
// pass, so the stage's last pass takes 0 iterations: the line said 0 where the summary said 11.)
TEST(RunCli, NewtonStageLinesAddUpToTheSummary) {
  const std::string dir = tmp_dir("newton_count");
  const std::string scene = dir + "/scene.toml";
  std::ofstream(scene) << "name = \"newton\"\nseed = 1\n[packing]\nn_grains = 600\n";
  const std::string text = output_of(std::string(GRANWAVE_BINARY) + " prepare " + scene + " --out " + dir, dir);
  long stages = 0, lines = 0;
  const std::regex stage("after ([0-9]+) Newton iterations");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), stage); it != std::sregex_iterator(); ++it, ++lines)
    stages += std::stol((*it)[1]);
  std::smatch total;
  ASSERT_TRUE(std::regex_search(text, total, std::regex("newton ([0-9]+) iterations"))) << text;
  EXPECT_GT(lines, 0) << text;
  EXPECT_GT(std::stol(total[1]), 0) << text;
  EXPECT_EQ(stages, std::stol(total[1])) << text;
  fs::remove_all(dir);
}

}  // namespace

namespace {

// A run that reaches equilibrium before run.max_time ends its progress bar at 100 %, saying why
// (the bar counts steps against run.max_time; it stopped where equilibrium came, about 56 %).
TEST(RunCli, ProgressBarEndsAtTheFullRunWithItsReason) {
  const std::string dir = tmp_dir("progress");
  const std::string scene = write_scene(dir, "");
  const std::string text = output_of(std::string(GRANWAVE_BINARY) + " run " + scene + " --packing " +
                                         shared_packing() + " --out " + dir + " --threads 1", dir);
  ASSERT_NE(text.find("equilibrium     reached"), std::string::npos) << text;
  const auto done = text.find("run: done in");
  ASSERT_NE(done, std::string::npos) << text;
  const auto bar = text.rfind("100.0%", done);
  ASSERT_NE(bar, std::string::npos) << text;
  EXPECT_NE(text.substr(bar, done - bar).find(": equilibrium"), std::string::npos) << text;
  fs::remove_all(dir);
}

}  // namespace

namespace {

// prepare --from measures the pressure on the grains it reads, with the walls frozen (the wall-wall
// pairs dropped): below the 2000 N/m the packing was prepared at, and labelled as such, not as the
// preparation's pressure.
TEST(RunCli, PrepareFromLabelsTheMeasuredPressure) {
  const std::string dir = tmp_dir("from_pressure");
  const std::string scene = write_scene(dir, "");
  const std::string gw = GRANWAVE_BINARY;
  ASSERT_EQ(run(gw + " export " + shared_packing() + " --format lammps-data --out " + dir + "/packing.data"), 0);
  const std::string text = output_of(gw + " prepare " + scene + " --from " + dir + "/packing.data --out " + dir + "/from", dir);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("pressure +([0-9.e+-]+) N/m([^\n]*)"))) << text;
  const double p = std::stod(m[1]);  // [N/m]
  EXPECT_LT(p, 2000.0) << text;
  EXPECT_NE(m[2].str().find("of the grains as read"), std::string::npos) << text;
  EXPECT_NE(m[2].str().find("not the pressure they were prepared at"), std::string::npos) << text;
  fs::remove_all(dir);
}

}  // namespace
