// `granwave paper` end to end at its tiny test scale (issue 11 §3): the report has a row for every
// number and figure of the paper with an agree? verdict, paper.json holds physically ordered cell
// statistics, a realisation's packing derived from a cell is the one `prepare` makes with the same
// tiling and walls, a second `paper` in the folder is refused while one runs, and a rerun makes
// nothing again, even after a lock holder was killed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <thread>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "io/h5.h"

namespace {

namespace fs = std::filesystem;
const auto* kScratch = granwave::test::remove_scratch_at_exit("paper_cli");
using granwave::test::run_granwave;
using granwave::test::slurp;

const std::string kScenes = GRANWAVE_SOURCE_DIR "/scenes/paper";


/// The rows of report.md's table: the lines between its header and the first blank line.
std::vector<std::string> table_rows(const std::string& report) {
  std::istringstream in(report);
  std::vector<std::string> rows;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| figure | quantity | paper | granwave ± error | agree? |", 0) == 0) {
      inside = true;
      std::getline(in, line);  // | --- |
      continue;
    }
    if (inside && line.empty()) break;
    if (inside) rows.push_back(line);
  }
  return rows;
}

std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> out;
  std::size_t start = 1;
  while (start < row.size()) {
    const std::size_t end = row.find(" | ", start);
    out.push_back(row.substr(start + (row[start] == ' '), (end == std::string::npos ? row.size() - 2 : end) - start -
                                                              (row[start] == ' ')));
    if (end == std::string::npos) break;
    start = end + 2;
  }
  return out;
}

void report_has_every_row_with_a_verdict(const fs::path& out) {
  const std::string report = slurp(out / "report.md");
  const auto rows = table_rows(report);
  // Every number and statement of the paper that the report compares (issue 11 §3).
  const std::vector<std::string> expected{
      "φ at 2000 N/m", "Z at 2000 N/m", "Z (rattlers counted) at 2000 N/m", "φ at 200 N/m", "Z at 200 N/m",
      "Z (rattlers counted) at 200 N/m", "φ at 20 N/m", "Z at 20 N/m", "Z (rattlers counted) at 20 N/m",
      "a in Z − Z_c ∼ p^a, Z_c = 3.8", "a in Z − Z_c ∼ p^a, Z_c = 3.8, rattlers counted", "Z_c with Z_c free",
      "Z_c with Z_c free, rattlers counted", "first maximum A smaller at larger depth",
      "A, B, A′, B′ at every probe", "exponent b of c ∝ p^b", "a single peak of σ_yy at every depth",
      "W/|y| (simulation) at 2·10³ N/m", "W/|y| (elastic, layer_rough)", "W/|y| (elastic, strip_rough)",
      "W/|y| at 20 N/m", "W/|y| at 200 N/m", "W/|y| at 2000 N/m", "W/|y| at 2e+04 N/m", "W/|y| at 2e+05 N/m",
      "d(W/|y|)/d log₁₀ p", "wall shear stress grows with p (μ = 0)", "smooth-wall elastic fits best at the lowest p",
      "σ_xx saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", "σ_xy saturates: Δ(L₂, L₃) < Δ(L₁, L₂)",
      "σ_yy the least size-sensitive component"};
  ASSERT_EQ(rows.size(), expected.size()) << report;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto c = cells_of(rows[i]);
    ASSERT_GE(c.size(), 6u) << rows[i];
    EXPECT_EQ(c[1], expected[i]);
    // Every row is judged: with the tiny scale's realisations every quantity exists.
    EXPECT_TRUE(c[4] == "yes" || c[4] == "**no**") << rows[i];
    EXPECT_NE(c[3], "n/a") << rows[i];
  }
  // Every section of the paper is there.
  for (const char* s : {"## Fig. 2", "## Fig. 3", "## Fig. 4", "## Fig. 5a", "## Fig. 5b", "## Finite size",
                        "## Where granwave differs from the paper, and why", "## Beyond the paper",
                        "## Not done here"})
    EXPECT_NE(report.find(s), std::string::npos) << s;
}

void cell_statistics_follow_the_pressure(const fs::path& out) {
  std::ifstream in(out / "paper.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["cells"].size(), 5u);
  auto v = [&](int p, const char* k) { return j["cells"][p][k]["value"].get<double>(); };
  // Compressing harder packs denser with more contacts (three decades apart: far beyond the
  // seed-to-seed scatter of ~0.001 in φ and ~0.01 in Z at N = 600).
  EXPECT_LT(v(0, "phi"), v(2, "phi"));
  EXPECT_LT(v(2, "phi"), v(4, "phi"));
  EXPECT_LT(v(0, "z"), v(2, "z"));
  EXPECT_LT(v(2, "z"), v(4, "z"));
  for (int p = 0; p < 5; ++p) {
    // Excluding rattlers (grains with < 2 contacts) can only raise the mean coordination.
    EXPECT_GE(v(p, "z"), v(p, "z_all") - 1e-12);
    // Frictionless packings are jammed at Z ≥ 4 minus the few floaters (paper: Z_c ≈ 3.8 to 4).
    EXPECT_GT(v(p, "z"), 3.7);
  }
}

void derived_packing_is_what_prepare_makes(const fs::path& out) {
  // Realisation 0 of Fig. 5a at 2e3 N/m: the cell of seed 1 tiled 2 × 2 with walls. `prepare` with
  // the same keys must give the same grains to the bit.
  const fs::path d = granwave::test::fresh_dir("paper_cli", "prepare");
  const auto r = run_granwave(d, "prepare " + kScenes + "/p2e3.toml --set packing.n_grains=600 --set packing.tile_x=2 "
                                 "--set packing.tile_y=2 --set packing.walls=true --threads 1 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = granwave::h5::File::open((d / "packing.h5").string());
  const auto b = granwave::h5::File::open((out / "cases/p2e3_L2cell_mu0.3_static/realization_0/packing.h5").string());
  for (const char* name : {"/grains/x", "/grains/y", "/grains/radius", "/box"}) EXPECT_EQ(a.read_doubles(name), b.read_doubles(name)) << name;
  EXPECT_EQ(a.read_bytes("/grains/is_wall"), b.read_bytes("/grains/is_wall"));
  EXPECT_EQ(a.read_scalar("/stats/z"), b.read_scalar("/stats/z"));
  EXPECT_EQ(a.read_scalar("/stats/pressure"), b.read_scalar("/stats/pressure"));
}

const std::string kTestScale = "paper --scale test --no-figures --quiet --jobs 2 --threads 1 --scenes " + kScenes + " --out ";

/// A process that holds `dir`/.granwave.lock as `granwave paper` does (flock, its pid in the file) until it
/// is killed; returns its pid once it holds the lock.
pid_t hold_lock(const fs::path& dir) {
  int ready[2];
  if (::pipe(ready) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open((dir / ".granwave.lock").c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0 || ::flock(fd, LOCK_EX) != 0) ::_exit(1);
    char text[32];
    const int n = std::snprintf(text, sizeof text, "%d\n", static_cast<int>(::getpid()));
    if (::ftruncate(fd, 0) != 0 || ::write(fd, text, static_cast<std::size_t>(n)) != n) ::_exit(1);
    if (::write(ready[1], "1", 1) != 1) ::_exit(1);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  const bool ok = pid > 0 && ::read(ready[0], &c, 1) == 1;
  ::close(ready[0]);
  return ok ? pid : -1;
}

/// SIGKILL, then reap: the crash a lock must survive.
int kill_hard(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? WTERMSIG(status) : -1;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// A folder held by another `paper`: exit 2, the folder and the holder's pid named, nothing written
// or lost (the folder's files and the holder's pid in .granwave.lock as they were).
TEST(PaperCli, SecondPaperInAHeldFolderIsRefusedAndWritesNothing) {
  const fs::path out = granwave::test::fresh_dir("paper_cli", "held") / "out";
  fs::create_directories(out);
  { std::ofstream(out / "earlier.txt") << "made before"; }
  const pid_t holder = hold_lock(out);
  ASSERT_GT(holder, 0);
  const std::string lock_before = slurp(out / ".granwave.lock");
  const auto r = run_granwave(out.parent_path(), kTestScale + out.string());
  EXPECT_EQ(kill_hard(holder), SIGKILL);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pid " + std::to_string(holder)), std::string::npos) << r.err;
  EXPECT_EQ(listing(out), (std::set<std::string>{".granwave.lock", "earlier.txt"}));
  EXPECT_EQ(slurp(out / "earlier.txt"), "made before");
  EXPECT_EQ(slurp(out / ".granwave.lock"), lock_before);
}

/// Starts `granwave paper` at the test scale into `out` in the background; its pid.
pid_t start_paper(const fs::path& out) {
  std::vector<std::string> args{GRANWAVE_BINARY, "paper", "--scale", "test", "--no-figures", "--quiet", "--jobs", "2",
                                "--threads", "1", "--scenes", kScenes, "--out", out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const std::string err = (out.parent_path() / "first_stderr.txt").string();
  posix_spawn_file_actions_addopen(&io, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&io);
  return pid;
}

void rerun_makes_nothing_again(const fs::path& out) {
  const fs::path run = out / "cases/p2e3_L1cell_mu0.3_hybrid/realization_0/run.h5";
  const fs::path cell = out / "cells/p2e1/seed_1/packing.h5";
  ASSERT_TRUE(fs::exists(run) && fs::exists(cell));
  const auto t_run = fs::last_write_time(run), t_cell = fs::last_write_time(cell);
  // The last holder of the lock was killed: its lock went with it.
  const pid_t holder = hold_lock(out);
  ASSERT_GT(holder, 0);
  EXPECT_EQ(kill_hard(holder), SIGKILL);
  const auto r = run_granwave(out.parent_path(), kTestScale + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(run), t_run);
  EXPECT_EQ(fs::last_write_time(cell), t_cell);
  EXPECT_TRUE(fs::exists(out / "report.md"));
}

// One test: the scale is made once (about a minute of two one-thread processes, the ctest budget
// of two cores) and every check reads it.
TEST(PaperCli, TestScaleEndToEnd) {
  const fs::path d = granwave::test::fresh_dir("paper_cli", "test_scale");
  const pid_t first = start_paper(d / "out");
  ASSERT_GT(first, 0);
  {
    SCOPED_TRACE("a second paper into the folder is refused while the first runs");
    // The first holds the lock once its pid is in .granwave.lock (it takes the lock before writing anything).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (slurp(d / "out/.granwave.lock") != std::to_string(first) + "\n" && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto second = run_granwave(d, kTestScale + (d / "out").string());
    EXPECT_EQ(second.code, 2) << second.err;
    EXPECT_NE(second.err.find("pid " + std::to_string(first)), std::string::npos) << second.err;
    EXPECT_NE(second.err.find((d / "out").string()), std::string::npos) << second.err;
  }
  int status = 0;
  ASSERT_EQ(::waitpid(first, &status, 0), first);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(d / "first_stderr.txt");
  {
    SCOPED_TRACE("the report has every row with a verdict");
    report_has_every_row_with_a_verdict(d / "out");
  }
  {
    SCOPED_TRACE("cell statistics follow the pressure");
    cell_statistics_follow_the_pressure(d / "out");
  }
  {
    SCOPED_TRACE("a derived packing is what prepare makes");
    derived_packing_is_what_prepare_makes(d / "out");
  }
  {
    SCOPED_TRACE("a rerun makes nothing again");
    rerun_makes_nothing_again(d / "out");
  }
}

TEST(PaperCli, UnknownScaleIsRefused) {
  const fs::path d = granwave::test::fresh_dir("paper_cli", "bad");
  const auto r = run_granwave(d, "paper --scale huge --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--scale"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "report.md"));
}

}  // namespace
