// Concurrent writers and result sets (io/folder_lock.h, io/result_set.h): two writers into one
// folder race with a delayed write and exactly one wins, with no corrupt file; a lock released by
// one run is the lock the next ones take; a write error or a kill between the renames of a commit
// leaves the earlier set whole or the new set whole. Failures are injected with strace (Debian
// package strace): the tests are skipped where it is missing or cannot trace.
//
// GRANWAVE_TEST_BINARY (optional) runs them against another granwave binary (an older build).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "../scratch_dir.h"
#include "tests/shared_folder.h"
#include "io/h5.h"
#include "io/run_file.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string binary() {
  const char* b = std::getenv("GRANWAVE_TEST_BINARY");
  return b && *b ? b : GRANWAVE_BINARY;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// strace, if it is installed and may trace here (ptrace can be forbidden in a container).
bool have_strace() {
  static const bool ok = std::system("strace -f -qq -o /dev/null true > /dev/null 2>&1") == 0;
  return ok;
}

#define REQUIRE_STRACE() \
  if (!have_strace()) GTEST_SKIP() << "strace is missing or cannot trace here (apt-get install strace)"

struct Child {
  pid_t pid = -1;
  std::string err;  // file of its stderr
};

/// Starts `args` (args[0] the program; "granwave" is the binary under test) with stdout to
/// /dev/null, stderr to `err`, and extra environment variables.
Child spawn(std::vector<std::string> args, const std::string& err, const std::vector<std::string>& env = {}) {
  for (auto& a : args)
    if (a == "granwave") a = binary();
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(126);
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return {pid, err};
}

int wait_exit(const Child& c) {
  int st = 0;
  if (waitpid(c.pid, &st, 0) != c.pid) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

int run(const std::vector<std::string>& args, const std::string& err, const std::vector<std::string>& env = {}) {
  return wait_exit(spawn(args, err, env));
}

/// strace in front of a command: follow threads, no output but the injected faults.
std::vector<std::string> traced(const std::string& inject, std::vector<std::string> args) {
  std::vector<std::string> a{"strace", "-f", "-qq", "-o", "/dev/null", "-e", inject};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

const std::string kScene =
    "name = \"race\"\nseed = 3\nthreads = 1\n[packing]\nn_grains = 200\n[probes]\npositions = \"0,-1;0,-2\"\n"
    "[run]\nmax_time = 2e-5\n";

fs::path scratch(const std::string& name) {
  static const bool once = [] {
    granwave::test::remove_scratch_at_exit("concurrency_cli");
    return true;
  }();
  (void)once;
  const fs::path d = granwave::test::fresh_dir("concurrency_cli", name);
  std::ofstream(d / "scene.toml") << kScene;
  return d;
}

/// A packing prepared once per ctest run for every test that runs.
fs::path shared_packing() {
  static const fs::path p =
      granwave::test::shared_folder("concurrency_packing", binary() + "\n" + kScene, [](const fs::path& d) {
        std::ofstream(d / "scene.toml") << kScene;
        EXPECT_EQ(run({"granwave", "prepare", (d / "scene.toml").string(), "--out", d.string(), "--quiet"},
                      (d / "err.txt").string()),
                  0)
            << slurp(d / "err.txt");
      }) /
      "packing.h5";
  return p;
}

/// A folder with the scene and a copy of the shared packing.
fs::path run_folder(const std::string& name) {
  const fs::path d = scratch(name);
  fs::copy_file(shared_packing(), d / "packing.h5");
  return d;
}

std::vector<std::string> run_args(const fs::path& d, const std::vector<std::string>& sets = {}) {
  std::vector<std::string> a{"granwave", "run", (d / "scene.toml").string(), "--out", d.string(), "--quiet"};
  for (const auto& s : sets) a.insert(a.end(), {"--set", s});
  return a;
}

/// Temporary or staged files left in `d` (none may be left once every writer has ended).
std::vector<std::string> leftovers(const fs::path& d) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string n = e.path().filename().string();
    if (n.size() > 4 && (n.compare(n.size() - 4, 4, ".tmp") == 0 || n.find(".staged") != std::string::npos))
      out.push_back(n);
  }
  return out;
}

/// A packing.h5 that is whole: readable, and its positions are not the zeros of a truncated file.
void expect_valid_packing(const fs::path& p) {
  const auto f = granwave::h5::File::open(p.string());
  const auto x = f.read_doubles("/grains/x");
  ASSERT_EQ(x.size(), 200u) << p;
  bool any = false;
  for (double v : x) any = any || v != 0.0;
  EXPECT_TRUE(any) << p << ": every /grains/x is zero";
}

/// The events of events.jsonl (kind, value) against run.h5's /events table: one run's set.
/// `where` names the case in a failure.
void expect_one_run(const fs::path& d, const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_TRUE(fs::exists(d / "run.h5"));
  ASSERT_TRUE(fs::exists(d / "events.jsonl"));
  const auto f = granwave::h5::File::open((d / "run.h5").string());  // a reader: completes a cut-short commit
  const auto table = granwave::io::read_events(f, "/events");
  std::vector<nlohmann::json> lines;
  std::istringstream in(slurp(d / "events.jsonl"));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), table.size()) << "events.jsonl and run.h5 are of different runs";
  for (std::size_t k = 0; k < table.size(); ++k) {
    EXPECT_EQ(lines[k]["kind"].get<std::string>(), table[k].kind) << k;
    const double v = lines[k]["value"].get<double>();
    EXPECT_NEAR(v, table[k].value, 1e-8 * std::abs(table[k].value)) << "event " << k << " of another run";
  }
  ASSERT_TRUE(fs::exists(d / "run.xdmf"));
}

std::size_t count_files(const fs::path& d) {
  std::size_t n = 0;
  for (auto it = fs::directory_iterator(d); it != fs::directory_iterator(); ++it) ++n;
  return n;
}

/// Waits until a file appears in `d` beyond the `before` it held: the first writer has started
/// writing (it holds the folder's lock from its first file on).
bool wait_first_file(const fs::path& d, std::size_t before) {
  for (int i = 0; i < 5000; ++i) {
    if (count_files(d) > before) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

// ---- 1. Concurrent writers

// Two `prepare` into one folder at once, many times, one with every write delayed 2 ms (strace),
// the other started 0 .. 60 ms after the first's first file: exactly one exits 0, the other exits
// 2 naming the folder, and packing.h5 is whole. Before the
// folder lock, prepare took none: the loser truncated the winner's temporary file (both exited
// 0 one after the other, or one with exit 4, or the winner with a file of zeros).
TEST(ConcurrencyCli, TwoPreparesIntoOneFolderHaveExactlyOneWinner) {
  REQUIRE_STRACE();
  for (int i = 0; i < 20; ++i) {
    SCOPED_TRACE("race " + std::to_string(i));
    const fs::path d = scratch("prepare_race");
    const fs::path log_a = d.string() + "_slow.txt", log_b = d.string() + "_fast.txt";
    const std::vector<std::string> args{"granwave", "prepare", (d / "scene.toml").string(), "--out", d.string(), "--quiet"};
    const std::size_t before = count_files(d);
    const Child slow = spawn(traced("inject=write,pwrite64:delay_enter=2000", args), log_a.string());
    // The second starts while the first writes (from its first file on, 0 .. 60 ms later): they overlap.
    ASSERT_TRUE(wait_first_file(d, before));
    std::this_thread::sleep_for(std::chrono::milliseconds(15 * (i % 5)));
    const Child fast = spawn(args, log_b.string());
    const int a = wait_exit(slow), b = wait_exit(fast);
    const std::string err_a = slurp(log_a), err_b = slurp(log_b);
    ASSERT_TRUE((a == 0 && b == 2) || (a == 2 && b == 0)) << "exits " << a << " and " << b << "\n" << err_a << err_b;
    const std::string& loser = a == 2 ? err_a : err_b;
    EXPECT_NE(loser.find(d.string() + ": another granwave"), std::string::npos) << loser;
    expect_valid_packing(d / "packing.h5");
    EXPECT_EQ(leftovers(d), std::vector<std::string>{});
  }
}

// The same for two `run` into one folder: one exits 0, the other 2 naming the folder; the run's
// files are one run's.
TEST(ConcurrencyCli, TwoRunsIntoOneFolderHaveExactlyOneWinner) {
  REQUIRE_STRACE();
  for (int i = 0; i < 10; ++i) {
    SCOPED_TRACE("race " + std::to_string(i));
    const fs::path d = run_folder("run_race");
    const fs::path log_a = d.string() + "_slow.txt", log_b = d.string() + "_fast.txt";
    const std::size_t before = count_files(d);
    const Child slow = spawn(traced("inject=write,pwrite64:delay_enter=2000", run_args(d)), log_a.string());
    ASSERT_TRUE(wait_first_file(d, before));
    std::this_thread::sleep_for(std::chrono::milliseconds(15 * (i % 5)));
    const Child fast = spawn(run_args(d, {"run.force_amplitude=2e-6"}), log_b.string());
    const int a = wait_exit(slow), b = wait_exit(fast);
    const std::string err_a = slurp(log_a), err_b = slurp(log_b);
    ASSERT_TRUE((a == 0 && b == 2) || (a == 2 && b == 0)) << "exits " << a << " and " << b << "\n" << err_a << err_b;
    EXPECT_NE((a == 2 ? err_a : err_b).find(d.string() + ": another granwave"), std::string::npos) << err_a << err_b;
    expect_one_run(d, "race " + std::to_string(i));
    EXPECT_EQ(leftovers(d), std::vector<std::string>{});
  }
}

/// Waits until `d` holds a temporary run.h5 of a running run (it holds the folder's lock then).
bool wait_recording(const fs::path& d) {
  for (int i = 0; i < 1500; ++i) {
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("run.h5.", 0) == 0 && n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0) return true;
    }
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

// The lock a run releases is the lock the next ones take. B opens the lock file while A holds it
// and reaches flock(2) only 2 s later (strace delays it); meanwhile A ends and C takes the lock.
// B must then be refused (exit 2) and C's run go on as if alone. Before, the lock file was
// unlinked on release: B locked the old inode, C a new file, both ran, and B's clean-up of
// "stale" temporaries deleted C's run.h5.tmp.
TEST(ConcurrencyCli, ARunWaitingOnAReleasedLockIsStillRefused) {
  REQUIRE_STRACE();
  const fs::path d = run_folder("lock_handoff");
  const std::vector<std::string> long_run = run_args(d, {"run.max_time=1.0", "run.residual_tolerance=1e-300"});
  const Child a = spawn(long_run, (d / "a.txt").string());
  ASSERT_TRUE(wait_recording(d)) << slurp(d / "a.txt");
  // HDF5's own file locks are flocks too: off in B, so its first flock is the folder's lock.
  const Child b = spawn(traced("inject=flock:delay_enter=2000000:when=1", run_args(d)), (d / "b.txt").string(),
                        {"HDF5_USE_FILE_LOCKING=FALSE"});
  std::this_thread::sleep_for(1000ms);  // B has opened the lock file and waits in flock
  kill(a.pid, SIGINT);
  EXPECT_EQ(wait_exit(a), 130) << slurp(d / "a.txt");
  const Child c = spawn(long_run, (d / "c.txt").string());
  for (const auto& e : fs::directory_iterator(d))  // A's temporary is gone; wait for C's
    ASSERT_FALSE(e.path().filename().string().rfind("run.h5.", 0) == 0 && e.path().extension() == ".tmp");
  ASSERT_TRUE(wait_recording(d)) << slurp(d / "c.txt");
  const int code_b = wait_exit(b);
  const bool c_alive = waitpid(c.pid, nullptr, WNOHANG) == 0;
  kill(c.pid, SIGINT);
  const int code_c = wait_exit(c);
  EXPECT_EQ(code_b, 2) << "B ran beside C: " << slurp(d / "b.txt");
  EXPECT_NE(slurp(d / "b.txt").find(d.string() + ": another granwave"), std::string::npos) << slurp(d / "b.txt");
  EXPECT_TRUE(c_alive) << slurp(d / "c.txt");
  EXPECT_EQ(code_c, 130) << slurp(d / "c.txt");
  const auto f = granwave::h5::File::open((d / "run.interrupted.h5").string());
  EXPECT_EQ(f.read_attr_string("/", "status"), "interrupted");
  EXPECT_TRUE(fs::exists(d / ".granwave.lock"));
}

// ---- 2. Results that belong together

/// How many `syscall` calls `args` makes when it succeeds (strace -c would also count threads).
int count_calls(const std::string& syscalls, const std::vector<std::string>& args, const fs::path& trace) {
  std::vector<std::string> a{"strace", "-f", "-qq", "-o", trace.string(), "-e", "trace=" + syscalls};
  a.insert(a.end(), args.begin(), args.end());
  if (run(a, (trace.string() + ".err")) != 0) return -1;
  std::istringstream in(slurp(trace));
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.find("resumed>") == std::string::npos) ++n;
  return n;
}

// A rerun whose n-th write(2) fails with ENOSPC, for every n of the run's text files: exit 4
// with the earlier run.h5, events.jsonl (and run.xdmf) whole, or exit 0 with the new set whole.
// Before, run.h5 was renamed before events.jsonl was written: a failure there left the new
// run.h5 beside the old events.jsonl.
TEST(ConcurrencyCli, AWriteErrorLeavesTheOldRunOrTheNewRunWhole) {
  REQUIRE_STRACE();
  const fs::path d = run_folder("run_write_error");
  ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0) << slurp(d / "err.txt");
  const std::vector<std::string> rerun = run_args(d, {"run.force_amplitude=2e-6"});
  const int writes = count_calls("write", rerun, d / "trace.txt");
  ASSERT_GT(writes, 0);
  ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0);  // back to the first set
  for (int n = 1; n <= writes; ++n) {
    const std::string old_run = slurp(d / "run.h5"), old_events = slurp(d / "events.jsonl");
    const int code = run(traced("inject=write:error=ENOSPC:when=" + std::to_string(n), rerun), (d / "err.txt").string());
    SCOPED_TRACE("write " + std::to_string(n) + " of " + std::to_string(writes) + " fails: exit " +
                 std::to_string(code) + ": " + slurp(d / "err.txt"));
    ASSERT_TRUE(code == 0 || code == 4);
    if (code == 4) {
      EXPECT_TRUE(slurp(d / "run.h5") == old_run);
      EXPECT_TRUE(slurp(d / "events.jsonl") == old_events);
    }
    expect_one_run(d, "after write " + std::to_string(n));
    EXPECT_EQ(leftovers(d), std::vector<std::string>{});
    if (code == 0) {
      ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0);  // the first set again
    }
  }
}

// A rerun killed (SIGKILL) at its n-th rename(2), for every n: the folder then holds, as any
// reader sees it, the old set whole or the new set whole. Before, the files were renamed one by
// one with nothing to say a set was half renamed.
TEST(ConcurrencyCli, AKillBetweenRenamesLeavesTheOldRunOrTheNewRunWhole) {
  REQUIRE_STRACE();
  const fs::path d = run_folder("run_kill_rename");
  ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0) << slurp(d / "err.txt");
  const std::vector<std::string> rerun = run_args(d, {"run.force_amplitude=2e-6"});
  const int renames = count_calls("rename,renameat,renameat2", rerun, d / "trace.txt");
  ASSERT_GT(renames, 1);
  for (int n = 1; n <= renames; ++n) {
    ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0);  // the first set
    const int code = run(traced("inject=rename,renameat,renameat2:signal=KILL:when=" + std::to_string(n), rerun),
                         (d / "err.txt").string());
    SCOPED_TRACE("killed at rename " + std::to_string(n) + " of " + std::to_string(renames) + ": exit " +
                 std::to_string(code));
    EXPECT_EQ(code, 128 + SIGKILL);
    expect_one_run(d, "killed at rename " + std::to_string(n));
  }
}

/// analysis.h5's ν against summary.json's: one analysis's set.
void expect_one_analysis(const fs::path& d) {
  const auto f = granwave::h5::File::open((d / "analysis.h5").string());
  const double nu_h5 = f.read_attr_double("/geometry", "nu");
  const auto summary = nlohmann::json::parse(slurp(d / "summary.json"));
  EXPECT_EQ(summary["geometry"]["nu"].get<double>(), nu_h5) << "summary.json and analysis.h5 of different analyses";
  EXPECT_TRUE(fs::exists(d / "report.md"));
  EXPECT_TRUE(fs::exists(d / "analysis.xdmf"));
}

// The same for an analysis: a re-analysis with another ν whose n-th write fails leaves the
// earlier analysis.h5, summary.json, report.md whole (exit 4) or the new ones (exit 0).
TEST(ConcurrencyCli, AWriteErrorLeavesTheOldAnalysisOrTheNewAnalysisWhole) {
  REQUIRE_STRACE();
  const fs::path d = run_folder("analysis_write_error");
  ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0) << slurp(d / "err.txt");
  const std::vector<std::string> first{"granwave", "analyze", (d / "run.h5").string(), "--quiet"};
  std::vector<std::string> again = first;
  again.insert(again.end(), {"--set", "analysis.elastic_nu=0.35"});
  const int writes = count_calls("write", again, d / "trace.txt");
  ASSERT_GT(writes, 1);
  for (int n = 1; n <= writes; ++n) {
    ASSERT_EQ(run(first, (d / "err.txt").string()), 0) << slurp(d / "err.txt");
    const std::string old_summary = slurp(d / "summary.json"), old_report = slurp(d / "report.md");
    const int code = run(traced("inject=write:error=ENOSPC:when=" + std::to_string(n), again), (d / "err.txt").string());
    SCOPED_TRACE("write " + std::to_string(n) + " of " + std::to_string(writes) + " fails: exit " + std::to_string(code) +
                 ": " + slurp(d / "err.txt"));
    ASSERT_TRUE(code == 0 || code == 4);
    if (code == 4) {
      EXPECT_TRUE(slurp(d / "summary.json") == old_summary);
      EXPECT_TRUE(slurp(d / "report.md") == old_report);
    }
    expect_one_analysis(d);
    EXPECT_EQ(leftovers(d), std::vector<std::string>{});
  }
}

// prepare --csv whose n-th write fails: packing.h5 and packing.csv both stay the earlier ones
// (exit 4) or are both new (exit 0). Before, packing.h5 was renamed before the CSV was written.
TEST(ConcurrencyCli, PrepareCsvWriteErrorLeavesNoNewPackingBesideAnOldCsv) {
  REQUIRE_STRACE();
  const fs::path d = scratch("prepare_csv");
  std::vector<std::string> args{"granwave", "prepare", (d / "scene.toml").string(), "--out", d.string(), "--csv", "--quiet"};
  ASSERT_EQ(run(args, (d / "err.txt").string()), 0) << slurp(d / "err.txt");
  const std::string old_h5 = slurp(d / "packing.h5"), old_csv = slurp(d / "packing.csv");
  args.insert(args.end(), {"--set", "seed=4"});
  const int writes = count_calls("write", args, d / "trace.txt");
  ASSERT_GT(writes, 0);
  const std::string new_csv = slurp(d / "packing.csv");
  ASSERT_NE(new_csv, old_csv);
  for (int n = 1; n <= writes; ++n) {
    const std::string h5_before = slurp(d / "packing.h5"), csv_before = slurp(d / "packing.csv");
    const int code = run(traced("inject=write:error=ENOSPC:when=" + std::to_string(n), args), (d / "err.txt").string());
    SCOPED_TRACE("write " + std::to_string(n) + " fails: exit " + std::to_string(code) + ": " + slurp(d / "err.txt"));
    ASSERT_TRUE(code == 0 || code == 4);
    if (code == 4) {
      EXPECT_TRUE(slurp(d / "packing.h5") == h5_before);
      EXPECT_TRUE(slurp(d / "packing.csv") == csv_before);
    } else {
      EXPECT_EQ(slurp(d / "packing.csv"), new_csv);
    }
    EXPECT_EQ(leftovers(d), std::vector<std::string>{});
  }
}

// render whose n-th write fails (ten n spread over its five pictures' writes): no picture under a
// final name, or all five. Before, the pictures drawn before the failure were kept.
TEST(ConcurrencyCli, RenderWriteErrorLeavesNoPicture) {
  REQUIRE_STRACE();
  const fs::path d = run_folder("render_write_error");
  ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0) << slurp(d / "err.txt");
  const std::vector<std::string> args{"granwave", "render", (d / "run.h5").string(), "--out", (d / "r").string(),
                                      "--size", "256x256", "--quiet"};
  const int writes = count_calls("write", args, d / "trace.txt");
  ASSERT_GT(writes, 0);
  std::vector<int> failing;  // spread over the pictures' writes, the last one's included
  for (int k = 1; k <= 10; ++k) failing.push_back(std::max(1, writes * k / 10));
  for (const int n : failing) {
    fs::remove_all(d / "r");
    const int code = run(traced("inject=write:error=ENOSPC:when=" + std::to_string(n), args), (d / "err.txt").string());
    SCOPED_TRACE("write " + std::to_string(n) + " fails: exit " + std::to_string(code) + ": " + slurp(d / "err.txt"));
    int pictures = 0;
    for (const char* f : {"force_chains.png", "force_changes.png", "static_sigma_xx.png", "static_sigma_yy.png",
                          "static_sigma_xy.png"})
      pictures += fs::exists(d / "r/pictures" / f);
    EXPECT_EQ(pictures, code == 0 ? 5 : 0);
    EXPECT_EQ(leftovers(d / "r"), std::vector<std::string>{});
  }
}

// A run that completes removes the run.interrupted.h5 and run.unstable.h5 (and their events) of
// earlier runs: they no longer describe the folder's result. Before, only a resume's own source
// was removed.
TEST(ConcurrencyCli, ACompleteRunRemovesStaleInterruptedAndUnstableFiles) {
  const fs::path d = run_folder("stale_partial");
  EXPECT_EQ(run(run_args(d, {"run.force_amplitude=1e3"}), (d / "err.txt").string()), 3) << slurp(d / "err.txt");
  ASSERT_TRUE(fs::exists(d / "run.unstable.h5"));
  std::vector<std::string> interrupted = run_args(d);
  interrupted.insert(interrupted.end(), {"--test-interrupt-at-step", "5"});
  EXPECT_EQ(run(interrupted, (d / "err.txt").string()), 130)
      << slurp(d / "err.txt");
  ASSERT_TRUE(fs::exists(d / "run.interrupted.h5"));
  ASSERT_EQ(run(run_args(d), (d / "err.txt").string()), 0) << slurp(d / "err.txt");
  for (const char* f : {"run.unstable.h5", "events.unstable.jsonl", "run.interrupted.h5", "events.interrupted.jsonl"})
    EXPECT_FALSE(fs::exists(d / f)) << f;
  expect_one_run(d, "complete");
}

}  // namespace
