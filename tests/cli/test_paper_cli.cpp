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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <regex>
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
#include "analysis/number_text.h"
#include "analysis/paper_report.h"
#include "run/scene.h"
#include "io/h5.h"
#include "io/packing_io.h"
#include "sim/prepare.h"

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
      "φ at 2000 N/m", "Z at 2000 N/m", "φ at 200 N/m", "Z at 200 N/m", "φ at 20 N/m", "Z at 20 N/m",
      "a in Z − Z_c ∼ p^a, Z_c = 3.8", "Z_c with Z_c free", "first maximum A smaller at larger depth",
      "A, B, A′, B′ at every probe", "a single peak of σ_yy at every depth", "W/|y| (simulation) at 2·10³ N/m",
      "W/|y| (elastic, half-plane, the paper's depths)", "W/|y| at 20 N/m", "W/|y| at 200 N/m", "W/|y| at 2000 N/m",
      "W/|y| at 2e+04 N/m", "W/|y| at 2e+05 N/m", "d(W/|y|)/d log₁₀ p", "wall shear stress grows with p (μ = 0)",
      "smooth-wall elastic fits best at the lowest p", "σ_xx saturates: Δ(L₂, L₃) < Δ(L₁, L₂)",
      "σ_xy saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", "σ_yy the least size-sensitive component"};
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


/// The cells of the table row of `quantity` (empty if none).
std::vector<std::string> row_of(const std::string& report, const std::string& quantity) {
  for (const auto& r : table_rows(report)) {
    const auto c = cells_of(r);
    if (c.size() >= 6 && c[1] == quantity) return c;
  }
  return {};
}

/// "v ± e" → {v, e}, "v" → {v, 0}.
std::pair<double, double> parse_pm(const std::string& text) {
  const std::size_t pm = text.find(" ± ");
  if (pm == std::string::npos) return {std::stod(text), 0.0};
  return {std::stod(text.substr(0, pm)), std::stod(text.substr(pm + 4))};
}
/// Half a unit of the last printed digit of the number that starts `text`.
double half_digit(const std::string& text) {
  std::size_t used = 0;
  (void)std::stod(text, &used);
  return granwave::analysis::quoted_precision(text.substr(0, used));
}

nlohmann::json paper_json(const fs::path& out) {
  std::ifstream in(out / "paper.json");
  return nlohmann::json::parse(in);
}

const std::vector<std::string> kPressureNames{"p2e1", "p2e2", "p2e3", "p2e4", "p2e5"};
const std::vector<double> kPressures{2e1, 2e2, 2e3, 2e4, 2e5};

// The paper's Z counts its floaters: its rows hold Z over all mobile grains (/stats/z_all), and
// the backbone rule is said. The backbone count itself is checked against the simulation's own
// rattler removal (sim/prepare.cpp measure_packing, a separate implementation): with the cells'
// rule (< 2 contacts) it must give their /stats/z, with none their /stats/z_all.
void z_is_compared_over_all_mobile_grains(const fs::path& out) {
  const std::string report = slurp(out / "report.md");
  const auto j = paper_json(out);
  for (int p = 0; p <= 2; ++p) {
    const auto c = row_of(report, "Z at " + granwave::analysis::detail::num(kPressures[p]) + " N/m");
    ASSERT_FALSE(c.empty()) << p;
    EXPECT_NEAR(parse_pm(c[3]).first, j["cells"][p]["z_all"]["value"].get<double>(), half_digit(c[3])) << c[3];
  }
  EXPECT_NE(report.find("fewer than 3 = d + 1 force-bearing contacts"), std::string::npos);
  for (int k = 0; k < 2; ++k) {
    const std::string cell = (out / ("cells/p2e3/seed_" + std::to_string(1 + k)) / "packing.h5").string();
    granwave::PackingContacts contacts;
    const granwave::Packing pk = granwave::read_packing_h5(cell, &contacts);
    const std::size_t n = pk.grains.size();
    EXPECT_NEAR(granwave::analysis::backbone(n, contacts.i, contacts.j, 2).z, pk.stats.z, 1e-12);
    EXPECT_NEAR(granwave::analysis::backbone(n, contacts.i, contacts.j, 0).z, pk.stats.z_all, 1e-12);
  }
}

// Every φ row's error is the seeds' standard error and the protocol's ±0.003 in quadrature.
void phi_carries_the_protocol_spread(const fs::path& out) {
  const std::string report = slurp(out / "report.md");
  const auto j = paper_json(out);
  for (int p = 0; p <= 2; ++p) {
    const auto c = row_of(report, "φ at " + granwave::analysis::detail::num(kPressures[p]) + " N/m");
    ASSERT_FALSE(c.empty()) << p;
    const double se = j["cells"][p]["phi"]["error"].get<double>();
    const double printed = parse_pm(c[3]).second;
    EXPECT_NEAR(printed, std::hypot(se, 0.003), half_digit(c[3].substr(c[3].find(" ± ") + 4))) << c[3];
  }
}

// The paper's elastic width against Flamant's half-plane over the paper's depths 2 … 18 l: the
// closed form 2√(√2 − 1) widened by the references' Gaussian load (s = 0.5 l) by the relative
// 2.62 s² n / Σ d² to first order (tests/analysis/test_paper_report.cpp derives the 2.62): over
// d = 2 … 18, 2.62 · 0.25 · 17 / 2109 = 0.0053; the (s/d)⁴ terms of the shallow rows ~ 1e-3.
void half_plane_is_the_papers_elastic_reference(const fs::path& out) {
  const std::string report = slurp(out / "report.md");
  const auto c = row_of(report, "W/|y| (elastic, half-plane, the paper's depths)");
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c[2], "1.30");
  double dd = 0.0;
  for (int d = 2; d <= 18; ++d) dd += d * d;
  const double expected = 2.0 * std::sqrt(std::sqrt(2.0) - 1.0) * (1.0 + 2.62 * 0.25 * 17.0 / dd);
  EXPECT_NEAR(parse_pm(c[3]).first, expected, 2e-3) << c[3];
  EXPECT_NE(report.find("| half-plane (Flamant) | "), std::string::npos);
  for (const char* ref : {"| layer_rough | ", "| strip_rough | "}) EXPECT_NE(report.find(ref), std::string::npos) << ref;
}

// The speed exponent is beyond the paper (no row of the table) and fitted only where Hertz holds:
// the pressures whose every cell has w/R ≤ 0.05 (sim/prepare.h hertz_warn_overlap), worked out
// here from the cells' ⟨f⟩ and radii; 2·10⁵ N/m is past it (w/R ∝ p^{2/3}).
void speed_exponent_is_beyond_the_paper_where_hertz_holds(const fs::path& out) {
  const std::string report = slurp(out / "report.md");
  for (const auto& r : table_rows(report)) EXPECT_EQ(r.find("exponent b"), std::string::npos) << r;
  const std::size_t beyond = report.find("## Beyond the paper");
  ASSERT_NE(beyond, std::string::npos);
  EXPECT_NE(report.find("**Wave speed against pressure**: not a claim of the paper", beyond), std::string::npos);
  const auto j = paper_json(out);
  std::vector<double> hertz_p, c, e;
  for (std::size_t p = 0; p < kPressures.size(); ++p) {
    const auto scene = granwave::load_scene(kScenes + "/" + kPressureNames[p] + ".toml");
    bool holds = true;
    for (const char* seed : {"seed_1", "seed_2"}) {
      const std::string cell = (out / "cells" / kPressureNames[p] / seed / "packing.h5").string();
      if (!fs::exists(cell)) continue;
      const auto f = granwave::h5::File::open(cell);
      const auto radius = f.read_doubles("/grains/radius");
      double r = 0.0;
      for (double v : radius) r += v / static_cast<double>(radius.size());
      holds = holds && granwave::overlap_ratio(f.read_scalar("/stats/mean_force"), r, scene.material) <= 0.05;
    }
    if (!holds) continue;
    hertz_p.push_back(kPressures[p]);
    c.push_back(j["speed_front_m_per_s"][p]["value"].get<double>());
    const auto& err = j["speed_front_m_per_s"][p]["error"];
    e.push_back(std::max(err.is_number() ? err.get<double>() : 0.0, 1.0));
  }
  EXPECT_EQ(j["fit_speed"]["pressures_N_per_m"].get<std::vector<double>>(), hertz_p);
  EXPECT_TRUE(std::find(hertz_p.begin(), hertz_p.end(), 2e5) == hertz_p.end());
  const auto fit = granwave::analysis::fit_power_law(hertz_p, c, e);
  EXPECT_NEAR(j["fit_speed"]["b"].get<double>(), fit.slope, 1e-12);
}

// "No appreciable pressure dependence" is a bound: granwave's column gives |slope| + 2σ of the
// weighted line (paper.json width_trend), printed to four digits.
void pressure_dependence_is_a_bound(const fs::path& out) {
  const auto c = row_of(slurp(out / "report.md"), "d(W/|y|)/d log₁₀ p");
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c[2], "no appreciable pressure dependence");
  const std::string head = "|d(W/|y|)/d log₁₀ p| < ";
  ASSERT_EQ(c[3].rfind(head, 0), 0u) << c[3];
  const auto j = paper_json(out);
  const double b = j["width_trend"]["slope"].get<double>(), s = j["width_trend"]["slope_error"].get<double>();
  const double bound = std::stod(c[3].substr(head.size()));
  EXPECT_NEAR(bound, std::abs(b) + 2.0 * s, 5e-4 * bound) << c[3];
  EXPECT_EQ(c[4], std::abs(b) <= 2.0 * s ? "yes" : "**no**");
}

// The prose is made from the table: every sentence "**quantity**: ours against the paper's P, …"
// shows the row's very strings, says "within the error" exactly when the row agrees, and its |Δ|
// and σ count follow from the printed numbers (each rounded to half its last digit: |Δ| to the
// sum of those, the σ count to that over σ, plus its own rounding 0.05 and the error's rounding).
// No other "within the error" is written by hand.
void prose_quotes_the_table(const fs::path& out) {
  const std::string report = slurp(out / "report.md");
  const std::regex sentence("\\*\\*([^*]+)\\*\\*: ([^*]+?) against the paper's ([^,]+), "
                            "(within the error \\(\\|Δ\\| = ([0-9.]+) ≤ 2σ = ([0-9.]+)\\)|\\|Δ\\| = ([0-9.]+), ([0-9.]+) σ)");
  int found = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), sentence); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    ++found;
    const auto c = row_of(report, m[1]);
    ASSERT_FALSE(c.empty()) << m[0];
    EXPECT_EQ(m[2].str(), c[3]) << m[0];
    EXPECT_EQ(m[3].str(), c[2]) << m[0];
    const bool within = m[5].matched;
    EXPECT_EQ(within, c[4] == "yes") << m[0];
    const auto [ov, oe] = parse_pm(c[3]);
    const auto [pv, pe_stated] = parse_pm(c[2]);
    const double pe = pe_stated > 0.0 ? pe_stated : granwave::analysis::quoted_precision(c[2]);
    const double sigma = std::hypot(oe, pe), gap = std::abs(ov - pv);
    const double rounding = half_digit(c[3]) + half_digit(c[2]);
    const std::string shown_gap = within ? m[5].str() : m[7].str();
    EXPECT_NEAR(std::stod(shown_gap), gap, rounding + half_digit(shown_gap)) << m[0];
    if (within) {
      EXPECT_LE(gap, 2.0 * sigma + rounding) << m[0];
    } else {
      const double n = std::stod(m[8].str());
      const double e_rounding = oe > 0.0 ? half_digit(c[3].substr(c[3].find(" ± ") + 4)) / oe : 0.0;
      EXPECT_NEAR(n, gap / sigma, 0.05 + rounding / sigma + n * e_rounding) << m[0];
      EXPECT_GT(gap, 2.0 * sigma - rounding) << m[0];
    }
  }
  EXPECT_GE(found, 5);
  const std::string made_prefix = "within the error (|Δ| = ";
  std::size_t hand = 0, made = 0;
  for (std::size_t at = report.find("within the error"); at != std::string::npos; at = report.find("within the error", at + 1))
    ++hand, made += report.compare(at, made_prefix.size(), made_prefix) == 0;
  EXPECT_EQ(hand, made);
}

/// Every paragraph of `text` that names `packing.protocol = "shake"` calls it granwave's own.
void shake_is_called_granwaves_own(const std::string& text, const std::string& where) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find("\n\n", start);
    if (end == std::string::npos) end = text.size();
    const std::string para = text.substr(start, end - start);
    if (para.find("protocol = \"shake\"") != std::string::npos) {
      EXPECT_NE(para.find("granwave's own"), std::string::npos) << where << ": " << para.substr(0, 300);
    }
    start = end + 2;
  }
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
    SCOPED_TRACE("Z over all mobile grains, as the paper's");
    z_is_compared_over_all_mobile_grains(d / "out");
  }
  {
    SCOPED_TRACE("φ carries the protocol spread");
    phi_carries_the_protocol_spread(d / "out");
  }
  {
    SCOPED_TRACE("the half-plane is the paper's elastic reference");
    half_plane_is_the_papers_elastic_reference(d / "out");
  }
  {
    SCOPED_TRACE("the speed exponent: beyond the paper, where Hertz holds");
    speed_exponent_is_beyond_the_paper_where_hertz_holds(d / "out");
  }
  {
    SCOPED_TRACE("no appreciable pressure dependence is a bound");
    pressure_dependence_is_a_bound(d / "out");
  }
  {
    SCOPED_TRACE("the prose quotes the table");
    prose_quotes_the_table(d / "out");
  }
  {
    SCOPED_TRACE("the report calls shake granwave's own");
    shake_is_called_granwaves_own(slurp(d / "out/report.md"), "report.md");
  }
  {
    SCOPED_TRACE("a rerun makes nothing again");
    rerun_makes_nothing_again(d / "out");
  }
}

// The paper's shaking is its frictionless compression: `packing.protocol = "shake"` is granwave's
// own design, and every description of it says so (the key's help, the README, every page of docs/ and of the
// benchmarks).
TEST(PaperCli, ShakeProtocolIsCalledGranwavesOwn) {
  const fs::path d = granwave::test::fresh_dir("paper_cli", "shake_words");
  const fs::path help_file = d / "help.txt";
  ASSERT_EQ(std::system(("\"" GRANWAVE_BINARY "\" prepare --help > \"" + help_file.string() + "\"").c_str()), 0);
  const std::string help = slurp(help_file);
  const std::size_t key = help.find("packing.protocol [–]");
  ASSERT_NE(key, std::string::npos) << help;
  const std::size_t next = help.find("packing.shake_amplitude [1]", key);  // the next key
  std::string entry = help.substr(key, next - key);
  for (char& ch : entry) if (ch == '\n') ch = ' ';
  EXPECT_NE(entry.find("granwave's own design, not the paper's"), std::string::npos) << entry;
  const fs::path src(GRANWAVE_SOURCE_DIR);
  std::vector<fs::path> docs = {src / "README.md", src / "bench/README.md"};
  for (const char* folder : {"docs", "bench/results"})
    for (const auto& e : fs::recursive_directory_iterator(src / folder))
      if (e.path().extension() == ".md") docs.push_back(e.path());
  for (const fs::path& doc : docs) shake_is_called_granwaves_own(slurp(doc), doc.string());
}

TEST(PaperCli, UnknownScaleIsRefused) {
  const fs::path d = granwave::test::fresh_dir("paper_cli", "bad");
  const auto r = run_granwave(d, "paper --scale huge --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--scale"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "report.md"));
}

}  // namespace
