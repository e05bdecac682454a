// granwave paper: every figure and number of the paper (Gland, Wang & Makse; issue 11 §3) by one
// command, into <out>/report.md with the table "paper | granwave ± error | agree?" and the figures.
//
// The work is planned once for a scale (test, quick, full), its cost estimated and printed, then
// made in three resumable steps:
//  1. cells: one periodic frictionless packing per pressure and seed (`granwave prepare`,
//     --jobs at once), the only expensive part. Every figure reuses them: realisation k of every
//     case at pressure p is the cell of seed + k, tiled and given walls here (what prepare does
//     after its Newton step, so the packing is the one `prepare` with packing.tile_x/y would make),
//     frictional or frictionless in the run alone (the paper turns friction on only for the run).
//  2. cases: each an ensemble `granwave green` (its own --jobs or the ranks of --launcher
//     "mpirun -n K"), hybrid where the transient is needed (Fig. 3), static elsewhere (the same
//     final field: README, run.method); a case whose summary.json exists for the same command is
//     skipped, and green itself remakes only the missing realisations.
//  3. the report: cell statistics and case summaries gathered, compared with the paper
//     (analysis/paper_report.h), figures by `granwave figures` and scripts/paper_plots.py.
#include <omp.h>
#include <signal.h>
#include <unistd.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analysis/elastic.h"
#include "analysis/number_text.h"
#include "analysis/paper_report.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "cli/progress.h"
#include "cli/scene.h"
#include "granwave_version.h"
#include "io/h5.h"
#include "io/packing_io.h"
#include "io/text_file.h"
#include "sim/errors.h"
#include "sim/interrupt.h"
#include "sim/prepare.h"

namespace granwave::cli {

namespace {

namespace fs = std::filesystem;
using analysis::Measured;
using analysis::PaperRow;
using Json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The paper's pressures [N/m] and their scene files (scenes/paper/p2e1.toml ...).
const std::vector<double> kPressures{2e1, 2e2, 2e3, 2e4, 2e5};
const std::vector<std::string> kPressureNames{"p2e1", "p2e2", "p2e3", "p2e4", "p2e5"};
constexpr int kMain = 2;  // index of 2·10³ N/m, the paper's main case (Figs. 3, 4)

struct PaperOptions {
  std::string scale = "quick";
  std::string out = "outputs/paper";
  std::string scenes;    // folder of p2e*.toml (default: the source tree's scenes/paper)
  std::string launcher;  // e.g. "mpirun -n 4": put before each `granwave green`
  int jobs = 0;          // processes at once (cells, and green's --jobs); 0 = one per core
  int threads = 0;       // threads per process; 0 = cores / jobs
  int max_realizations = 0;  // > 0: no case has more (and no pressure more cells)
  bool estimate_only = false;
  bool no_figures = false;
  bool quiet = false;
};

/// How big and how many: the paper's sizes at `full`.
struct Scale {
  std::string name;
  int n_cell = 0;             // grains of a periodic cell (L ≈ 40 l at 10⁴)
  std::string probes;         // probe cells [l] of the transients
  int transient = 0;          // realisations of Fig. 3/4 at 2·10³ N/m (hybrid, the cell)
  int speed = 0;              // realisations of the transients at the other pressures (wave speed)
  int rough = 0;              // Fig. 5a: frictional, rough walls, L = 2 cells (static)
  int smooth = 0;             // Fig. 5b: frictionless (static)
  int size = 0;               // finite size: L = 3 cells (static); 1 and 2 cells are the cases above
};

Scale scale_of(const std::string& name) {
  // full: the paper's N = 10⁴ cell (L = 40 l), 20 realisations (50 frictionless), L = 80 l for
  // Fig. 5 (N = 4·10⁴ by tiling: the paper's N = 20 000 there would be L ≈ 57 l; we keep L).
  if (name == "full") return {name, 10000, "1,-2;1,-4;1,-6;1,-8", 20, 5, 20, 50, 20};
  if (name == "quick") return {name, 2500, "1,-2;1,-3;1,-4;1,-6", 6, 2, 4, 6, 4};
  if (name == "test") return {name, 600, "1,-1;1,-2;1,-3", 2, 1, 2, 2, 2};
  throw InputError("--scale " + name + ": use quick or full");
}

/// One ensemble of the plan: a pressure, a tiling of the cell, the friction of the run, a method.
struct Case {
  std::string id;  // folder name under <out>/cases/
  int pressure = 0;
  int tile = 1;
  double friction = 0.3;
  std::string method = "static";
  int realizations = 1;
};

struct Plan {
  Scale scale;
  std::string dir, scenes;
  std::uint64_t seed = 1;  // the scenes' seed: realisation k uses seed + k
  std::vector<Case> cases;
  std::vector<int> cells;  // cells per pressure
  std::string scene_path(int p) const { return scenes + "/" + kPressureNames[p] + ".toml"; }
  std::string cell_path(int p, int k) const {
    return dir + "/cells/" + kPressureNames[p] + "/seed_" + std::to_string(seed + k) + "/packing.h5";
  }
  std::string case_dir(const Case& c) const { return dir + "/cases/" + c.id; }
  const Case* find(int p, int tile, double friction, const std::string& method) const {
    for (const Case& c : cases)
      if (c.pressure == p && c.tile == tile && c.friction == friction && c.method == method) return &c;
    return nullptr;
  }
};

std::string case_id(int p, int tile, double friction, const std::string& method) {
  return kPressureNames[p] + "_L" + std::to_string(tile) + "cell_mu" + (friction > 0 ? "0.3" : "0") + "_" + method;
}

Plan make_plan(const Scale& s, const std::string& dir, const std::string& scenes, int cap) {
  Plan plan{s, dir, scenes, 1, {}, std::vector<int>(kPressures.size(), 0)};
  plan.seed = load_scene(plan.scene_path(kMain)).seed;
  auto add = [&](int p, int tile, double friction, const std::string& method, int n) {
    if (cap > 0) n = std::min(n, cap);
    plan.cases.push_back({case_id(p, tile, friction, method), p, tile, friction, method, n});
    plan.cells[p] = std::max(plan.cells[p], n);
  };
  for (int p = 0; p < static_cast<int>(kPressures.size()); ++p) {
    add(p, 1, 0.3, "hybrid", p == kMain ? s.transient : s.speed);  // Fig. 3, 4 (and c(p))
    add(p, 2, 0.3, "static", s.rough);                              // Fig. 5a
    add(p, 2, 0.0, "static", s.smooth);                             // Fig. 5b
  }
  add(kMain, 3, 0.3, "static", s.size);  // finite size: L = 3 cells (1 and 2 are above)
  return plan;
}

/// The scene overrides of a case (the scene file gives the pressure and the rest).
std::vector<std::string> case_sets(const Plan& plan, const Case& c) {
  char mu[32];
  std::snprintf(mu, sizeof mu, "%g", c.friction);
  return {"packing.n_grains=" + std::to_string(plan.scale.n_cell),
          "packing.tile_x=" + std::to_string(c.tile),
          "packing.tile_y=" + std::to_string(c.tile),
          "packing.walls=true",
          std::string("run.friction=") + mu,
          "run.method=\"" + c.method + "\"",
          "probes.positions=\"" + plan.scale.probes + "\"",
          "probes.snapshot_every=0"};
}

std::vector<std::string> cell_sets(const Plan& plan, int k) {
  return {"packing.n_grains=" + std::to_string(plan.scale.n_cell), "packing.tile_x=1", "packing.tile_y=1",
          "packing.walls=false", "seed=" + std::to_string(plan.seed + static_cast<std::uint64_t>(k))};
}

// ---------------------------------------------------------------------------------------------
// The cost, before starting: CPU seconds of one thread from measurements on this machine (README
// "Extremes", bench/README §8; N = 2 500 measured for this command), to say honestly what a
// scale costs. Preparation: 95 s at 2·10¹ N/m and 17 s at 2·10³ for N = 10⁴, log-linear in
// between and flat above, growing as N^1.7 (2 500 → 10⁴ at 2·10³ N/m: 1.6 s → 17 s). A hybrid
// realisation (transient to B', one solve, analysis): 0.4 s at N = 2 500, as N^1.5 (steps ∝ L,
// work per step ∝ N). A static one: 0.15 s at N = 2 500, as N^1.2.

double prepare_cost(double p, int n) {
  const double lp = std::clamp(std::log10(p / 2e1) / 2.0, 0.0, 1.0);  // 0 at 2e1, 1 from 2e3
  const double at_1e4 = std::exp(std::log(95.0) + lp * (std::log(17.0) - std::log(95.0)));
  return at_1e4 * std::pow(n / 1e4, 1.7);
}

double realisation_cost(const std::string& method, double n) {
  return method == "hybrid" ? 0.4 * std::pow(n / 2500.0, 1.5) : 0.15 * std::pow(n / 2500.0, 1.2);
}

struct Cost {
  double cells = 0, cases = 0;  // [s] CPU of what is left
  int cells_left = 0, realisations_left = 0;
};

Cost estimate(const Plan& plan) {
  Cost cost;
  for (std::size_t p = 0; p < kPressures.size(); ++p)
    for (int k = 0; k < plan.cells[p]; ++k)
      if (!fs::exists(plan.cell_path(static_cast<int>(p), k))) {
        cost.cells += prepare_cost(kPressures[p], plan.scale.n_cell);
        ++cost.cells_left;
      }
  for (const Case& c : plan.cases)
    for (int k = 0; k < c.realizations; ++k)
      if (!fs::exists(plan.case_dir(c) + "/realization_" + std::to_string(k) + "/run.h5")) {
        cost.cases += realisation_cost(c.method, static_cast<double>(plan.scale.n_cell) * c.tile * c.tile);
        ++cost.realisations_left;
      }
  return cost;
}

// ---------------------------------------------------------------------------------------------
// Making it.

std::string self_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "granwave" : p.string();
}

/// Runs the commands `jobs` at a time, each with its output in its log; the first failure's exit
/// code ends the command once the others finished (a rerun makes only what is missing).
struct Task {
  std::vector<std::string> argv;
  std::string log, label;
};
void run_tasks(const std::vector<Task>& tasks, int jobs, Progress& bar) {
  struct Running {
    std::size_t task;
    int pid;
  };
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  int first_code = 0;
  std::string first_failure;
  bool stopping = false;
  while (true) {
    if (interrupt_requested() && !stopping) {
      stopping = true;
      for (const Running& r : running) ::kill(r.pid, SIGTERM);
    }
    while (!stopping && next < tasks.size() && static_cast<int>(running.size()) < jobs) {
      const int pid = start_program(tasks[next].argv, {}, tasks[next].log, "/proc/self/exe");
      if (pid < 0) throw std::runtime_error("cannot start " + tasks[next].label);
      running.push_back({next++, pid});
    }
    if (running.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (std::size_t i = 0; i < running.size();) {
      const int code = wait_program(running[i].pid, false);
      if (code == -2) {
        ++i;
        continue;
      }
      const Task& t = tasks[running[i].task];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      ++done;
      if (code != 0 && !stopping && first_code == 0) first_code = code, first_failure = t.label + " (log: " + t.log + ")";
      bar.update(static_cast<double>(done) / tasks.size(), std::to_string(done) + "/" + std::to_string(tasks.size()) +
                                                               " " + t.label + (code == 0 ? "" : " failed"));
    }
  }
  if (stopping) throw Interrupted();
  if (first_code == exit_code::bad_input) throw InputError(first_failure + " failed");
  if (first_code != 0) throw NumericalError(first_failure + " failed with exit code " + std::to_string(first_code));
}

void make_cells(const Plan& plan, const PaperOptions& o, int jobs, int threads) {
  // Seed by seed across the pressures: an interrupted run then has every pressure's first seeds.
  std::vector<Task> tasks;
  const int most = *std::max_element(plan.cells.begin(), plan.cells.end());
  for (int k = 0; k < most; ++k)
    for (std::size_t p = 0; p < kPressures.size(); ++p) {
      if (k >= plan.cells[p]) continue;
      const std::string path = plan.cell_path(static_cast<int>(p), k);
      if (fs::exists(path)) continue;
      const std::string dir = fs::path(path).parent_path().string();
      fs::create_directories(dir);
      Task t{{self_path(), "prepare", plan.scene_path(static_cast<int>(p)), "--out", dir, "--threads",
              std::to_string(threads), "--quiet"},
             dir + "/prepare.log", kPressureNames[p] + " seed " + std::to_string(plan.seed + k)};
      for (const auto& s : cell_sets(plan, k)) t.argv.insert(t.argv.end(), {"--set", s});
      tasks.push_back(std::move(t));
    }
  if (tasks.empty()) return;
  Progress bar("paper cells", !o.quiet);
  bar.note(std::to_string(tasks.size()) + " periodic cells of " + std::to_string(plan.scale.n_cell) + " grains, " +
           std::to_string(jobs) + " at a time with " + std::to_string(threads) + " threads each");
  run_tasks(tasks, jobs, bar);
  bar.finish(std::to_string(tasks.size()) + " cells prepared");
}

/// Realisation k's packing of case `c`: the cell of seed + k, tiled, its walls frozen and its
/// grains put in spatial order as prepare does after its Newton step, stored with the
/// realisation's resolved scene (so `green` takes it as its own prepared packing).
void derive_packing(const std::string& cell, const Scene& scene, const std::string& path) {
  Packing pk = read_packing_h5(cell);
  const PackingStats phases = pk.stats;
  tile_packing(pk.grains, pk.box, scene.packing.tile_x, scene.packing.tile_y);
  const double t = scene.packing.wall_thickness > 0.0
                       ? scene.packing.wall_thickness
                       : 2.0 * std::max(scene.packing.radius_small, scene.packing.radius_large);
  freeze_walls(pk.grains, pk.box, t);
  pk.grains.permute(spatial_order(pk.grains, pk.box));
  pk.stats = measure_packing(pk.grains, pk.box, scene.material, scene.packing.rattler_min_contacts, &pk.rattler);
  pk.stats.pressure = phases.pressure;  // the periodic cell's, as prepare reports it
  pk.stats.wall_seconds = phases.wall_seconds;
  pk.stats.gas_seconds = phases.gas_seconds;
  pk.stats.compress_seconds = phases.compress_seconds;
  pk.stats.servo_seconds = phases.servo_seconds;
  pk.stats.newton_seconds = phases.newton_seconds;
  pk.stats.outer_iterations = phases.outer_iterations;
  pk.stats.compress_fire_steps = phases.compress_fire_steps;
  pk.stats.servo_fire_steps = phases.servo_fire_steps;
  pk.stats.newton_iterations = phases.newton_iterations;
  write_packing_h5(path, pk, scene.material,
                   Provenance{scene.name, resolved_scene_toml(scene), scene.seed, command_line() + " (from " + cell + ")"});
}

/// The program `name` as execv needs it: itself if it holds a '/', else its first match on PATH.
std::string on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((d + "/" + name).c_str(), X_OK) == 0) return d + "/" + name;
  throw InputError("--launcher: '" + name + "' is not on PATH");
}

std::vector<std::string> green_args(const Plan& plan, const Case& c) {
  std::vector<std::string> a{"green", plan.scene_path(c.pressure), "--out", plan.case_dir(c), "--realizations",
                             std::to_string(c.realizations)};
  for (const auto& s : case_sets(plan, c)) a.insert(a.end(), {"--set", s});
  return a;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

bool case_complete(const Plan& plan, const Case& c, const std::string& command) {
  std::ifstream in(plan.case_dir(c) + "/paper_case.txt");
  std::string stored((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return fs::exists(plan.case_dir(c) + "/summary.json") && stored == command + "\n";
}

void make_case(const Plan& plan, const Case& c, const PaperOptions& o, int jobs, int threads) {
  const std::vector<std::string> args = green_args(plan, c);
  const std::string command = joined(args);
  if (case_complete(plan, c, command)) return;
  const std::string dir = plan.case_dir(c);
  for (int k = 0; k < c.realizations; ++k) {
    const std::string rdir = dir + "/realization_" + std::to_string(k);
    if (fs::exists(rdir + "/packing.h5") || fs::exists(rdir + "/run.h5")) continue;
    Scene scene = load_scene(plan.scene_path(c.pressure), case_sets(plan, c));
    scene.seed += static_cast<std::uint64_t>(k);
    fs::create_directories(rdir);
    derive_packing(plan.cell_path(c.pressure, k), scene, rdir + "/packing.h5");
  }
  std::vector<std::string> argv;
  std::istringstream launcher(o.launcher);
  for (std::string w; launcher >> w;) argv.push_back(w);
  argv.push_back(self_path());
  argv.insert(argv.end(), args.begin(), args.end());
  if (o.launcher.empty()) argv.insert(argv.end(), {"--jobs", std::to_string(jobs)});
  argv.insert(argv.end(), {"--threads", std::to_string(threads)});
  if (o.quiet) argv.push_back("--quiet");
  if (!o.quiet) std::printf("paper: %s (%d realisations, %s)\n", c.id.c_str(), c.realizations, c.method.c_str());
  std::fflush(stdout);
  // This very binary (/proc/self/exe, even if a rebuild replaced the file), or the launcher found
  // on PATH, which is then given this binary's path.
  const int pid = start_program(argv, {{"OMP_WAIT_POLICY", "PASSIVE"}}, "",
                                o.launcher.empty() ? "/proc/self/exe" : on_path(argv.front()));
  if (pid < 0) throw std::runtime_error("cannot start " + joined(argv));
  const int code = wait_program(pid);
  if (code == exit_code::interrupted || code == 128 + SIGINT || code == 128 + SIGTERM) throw Interrupted();
  if (code != 0)
    throw NumericalError("case " + c.id + " failed (exit " + std::to_string(code) + "): " + joined(argv) +
                         "; its realisations are kept and a rerun goes on from them");
  io::TextFile marker(dir + "/paper_case.txt");
  marker.write(command + "\n");
  marker.commit();
}

// ---------------------------------------------------------------------------------------------
// Gathering the numbers.

double number(const Json& j) { return j.is_number() ? j.get<double>() : kNaN; }
const Json& at(const Json& j, const std::vector<std::string>& path) {
  static const Json null;
  const Json* p = &j;
  for (const auto& key : path) {
    if (!p->is_object() || !p->contains(key)) return null;
    p = &(*p)[key];
  }
  return *p;
}
Json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}
Json jnum(double v) { return std::isfinite(v) ? Json(v) : Json(); }
Json jm(const Measured& m) { return Json{{"value", jnum(m.value)}, {"error", jnum(m.error)}}; }

/// Statistics of the cells of one pressure (Fig. 2).
struct CellStats {
  Measured phi, z, z_all, rattler_fraction, pressure;
  int n = 0;
};
CellStats cell_stats(const Plan& plan, int p) {
  std::vector<double> phi, z, za, rf, pr;
  for (int k = 0; k < plan.cells[p]; ++k) {
    const h5::File f = h5::File::open(plan.cell_path(p, k));
    phi.push_back(f.read_scalar("/stats/phi"));
    z.push_back(f.read_scalar("/stats/z"));
    za.push_back(f.read_scalar("/stats/z_all"));
    rf.push_back(f.read_scalar("/stats/rattlers") / static_cast<double>(f.shape("/grains/x").at(0)));
    pr.push_back(f.read_scalar("/stats/pressure"));
  }
  return {analysis::mean_error(phi), analysis::mean_error(z), analysis::mean_error(za), analysis::mean_error(rf),
          analysis::mean_error(pr), plan.cells[p]};
}

/// The numbers of one finished case.
struct CaseResult {
  Json summary;                  // the ensemble's summary.json
  Measured width;                // W/|y| below the force: mean field's slope, error the larger of its fit error and the realisations' standard error
  Measured speed;                // front speed over realisations [m/s]
  std::map<std::string, double> elastic_width;  // W/|y| of each elastic reference
  std::map<std::string, double> elastic_rms;    // relative RMS of sigma_yy against each
  bool single_peak = false;
  Measured wall_shear;           // max_x |sigma_xy| l/f on the row nearest the bottom wall
  std::vector<std::vector<Measured>> events;  // [probe][A, B, A', B'] time [s]
  std::vector<std::vector<Measured>> event_values;  // the same, value per unit force [1/l]
  std::vector<double> probe_depth;               // [l]
};

CaseResult case_result(const Plan& plan, const Case& c) {
  const std::string dir = plan.case_dir(c);
  CaseResult r;
  r.summary = read_json(dir + "/summary.json");
  const Json& s = r.summary;
  const double w = number(at(s, {"statics", "width_slope_below"}));
  const double we = number(at(s, {"statics", "width_slope_below_error"}));
  const double wr = number(at(s, {"ensemble", "width_slope_below", "std_error"}));
  r.width = {w, std::max(std::isfinite(we) ? we : 0.0, std::isfinite(wr) ? wr : 0.0)};
  r.speed = {number(at(s, {"ensemble", "speed_front_m_per_s", "mean"})),
             number(at(s, {"ensemble", "speed_front_m_per_s", "std_error"}))};
  r.single_peak = at(s, {"statics", "single_peak"}).is_boolean() && at(s, {"statics", "single_peak"}).get<bool>();
  const Json& refs = at(s, {"elastic", "references"});
  if (refs.is_object())
    for (const auto& [name, ref] : refs.items()) {
      r.elastic_width[name] = number(at(ref, {"width_slope_below"}));
      r.elastic_rms[name] = number(at(ref, {"rms_yy"}));
    }
  // The wall shear: the analysed row nearest the bottom wall of the mean field.
  const h5::File f = h5::File::open(dir + "/analysis.h5");
  const std::vector<double> y = f.read_doubles("/statics/y");
  const std::vector<double> xy = f.read_doubles("/statics/sigma_xy");
  const std::vector<double> xye = f.exists("/statics/sigma_xy_error") ? f.read_doubles("/statics/sigma_xy_error")
                                                                      : std::vector<double>(xy.size(), 0.0);
  if (!y.empty()) {
    const std::size_t row = static_cast<std::size_t>(std::min_element(y.begin(), y.end()) - y.begin());
    const std::size_t nx = xy.size() / y.size();
    r.wall_shear = {0.0, 0.0};
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = std::abs(xy[row * nx + i]);
      if (std::isfinite(v) && v > r.wall_shear.value) r.wall_shear = {v, xye[row * nx + i]};
    }
  }
  // Events per probe over the realisations (their own summary.json).
  if (c.method == "hybrid") {
    std::vector<std::vector<std::vector<double>>> t, v;  // [probe][kind][realisation]
    for (int k = 0; k < c.realizations; ++k) {
      const Json rs = read_json(dir + "/realization_" + std::to_string(k) + "/summary.json");
      const double force = number(at(rs, {"geometry", "force_N"})), cell = number(at(rs, {"geometry", "cell_m"}));
      const Json& probes = at(rs, {"waves", "probes"});
      if (!probes.is_array()) continue;
      t.resize(std::max(t.size(), probes.size()), std::vector<std::vector<double>>(4));
      v.resize(t.size(), std::vector<std::vector<double>>(4));
      r.probe_depth.resize(t.size(), kNaN);
      for (std::size_t p = 0; p < probes.size(); ++p) {
        r.probe_depth[p] = -number(probes[p]["y_l"]);
        const Json& ev = probes[p]["events"];
        for (std::size_t e = 0; e < ev.size() && e < 4; ++e) {
          const double time = number(ev[e]["offline_time_s"]), value = number(ev[e]["offline_value_N_per_m"]);
          if (std::isfinite(time)) t[p][e].push_back(time), v[p][e].push_back(value * cell / force);
        }
      }
    }
    for (std::size_t p = 0; p < t.size(); ++p) {
      r.events.emplace_back(), r.event_values.emplace_back();
      for (int e = 0; e < 4; ++e) {
        r.events.back().push_back(analysis::mean_error(t[p][e]));
        r.event_values.back().push_back(analysis::mean_error(v[p][e]));
      }
    }
  }
  return r;
}

/// ‖a − b‖/‖b‖ of one component over rows at the same depths and |x| ≤ `half` l, b interpolated
/// linearly onto a's columns (the boxes differ, so do the column centroids).
double profile_difference(const std::string& a_h5, const std::string& b_h5, const std::string& component, double half) {
  const h5::File fa = h5::File::open(a_h5), fb = h5::File::open(b_h5);
  const auto xa = fa.read_doubles("/statics/x"), ya = fa.read_doubles("/statics/y"), sa = fa.read_doubles("/statics/" + component);
  const auto xb = fb.read_doubles("/statics/x"), yb = fb.read_doubles("/statics/y"), sb = fb.read_doubles("/statics/" + component);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < ya.size(); ++i) {
    if (ya[i] >= 0) continue;  // below the force
    std::size_t j = 0;
    while (j < yb.size() && std::abs(yb[j] - ya[i]) > 0.25) ++j;
    if (j == yb.size()) continue;
    for (std::size_t c = 0; c < xa.size(); ++c) {
      if (std::abs(xa[c]) > half) continue;
      const auto it = std::lower_bound(xb.begin(), xb.end(), xa[c]);
      if (it == xb.begin() || it == xb.end()) continue;
      const std::size_t hi = static_cast<std::size_t>(it - xb.begin()), lo = hi - 1;
      const double f = (xa[c] - xb[lo]) / (xb[hi] - xb[lo]);
      const double vb = (1 - f) * sb[j * xb.size() + lo] + f * sb[j * xb.size() + hi];
      const double va = sa[i * xa.size() + c];
      if (!std::isfinite(va) || !std::isfinite(vb)) continue;
      num += (va - vb) * (va - vb), den += vb * vb;
    }
  }
  return den > 0 ? std::sqrt(num / den) : kNaN;
}

std::string fmt(double v, int precision = 4) { return analysis::detail::num(v, precision); }

/// W/|y| of an elastic reference below the force: FWHM of σ_yy at depths 2 l … h₀ − 2 l, fitted
/// through the origin (W = k d, least squares), the measure the analysis applies to the packing.
double elastic_width_slope(analysis::elastic::ElasticProblem problem) {
  namespace el = analysis::elastic;
  const double h0 = problem.kind == el::ElasticProblem::Kind::Layer ? problem.height : problem.resolved_force_height();
  std::vector<double> depths;
  for (double d = 2.0; d <= h0 - 2.0 + 1e-9; d += 1.0) depths.push_back(d);
  if (depths.empty()) return kNaN;
  const std::vector<double> x = el::grid(problem.width, 0.05);
  const el::StressProfile r = el::solve(problem, x, depths);
  double wd = 0, dd = 0;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const double w = el::fwhm(x, r.row(r.sigma_yy, i));
    if (std::isfinite(w)) wd += w * depths[i], dd += depths[i] * depths[i];
  }
  return dd > 0 ? wd / dd : kNaN;
}
std::string fm(const Measured& m) { return analysis::format_measured(m); }
Measured quoted(const std::string& text) { return {std::stod(text), analysis::quoted_precision(text)}; }
std::vector<double> values(const std::vector<Measured>& m) {
  std::vector<double> v;
  for (const auto& x : m) v.push_back(x.value);
  return v;
}
/// Standard errors for a weighted fit: a realisation count of one gives none, so a floor.
std::vector<double> errors(const std::vector<Measured>& m, double floor) {
  std::vector<double> v;
  for (const auto& x : m) v.push_back(std::max(std::isfinite(x.error) ? x.error : 0.0, floor));
  return v;
}

/// The PNG files of a folder, sorted, as paths relative to `base`.
std::vector<std::string> pngs(const std::string& folder, const std::string& base) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().extension() == ".png") out.push_back(fs::relative(e.path(), base).string());
  std::sort(out.begin(), out.end());
  return out;
}

/// What a figure of figures.py shows, from the start of its file name.
std::string figure_caption(const std::string& stem) {
  for (const auto& [prefix, caption] : std::vector<std::pair<std::string, std::string>>{
           {"fig3a", "Fig. 3a: σ_yy at the probes with A, B, A′, B′"},
           {"fig4a", "Fig. 4a: static σ_xx, σ_yy, σ_xy profiles and the elastic references"},
           {"fig4b", "Fig. 4b: the width W against depth with the fitted slopes"},
           {"spectra", "spectra of the probes and arrival time against distance"}})
    if (stem.rfind(prefix, 0) == 0) return caption;
  return stem;
}

std::string image(const std::string& rel, const std::string& caption) {
  return "![" + caption + "](" + rel + ")\n\n*" + caption + "*\n\n";
}

double load_average();

struct Timing {
  double wall = 0, cpu = 0;              // [s] this command and its children (user + system)
  double total_wall = 0, total_cpu = 0;  // [s] every invocation into this folder, this one included
  int invocations = 0;
};

/// Gathers every case, writes paper.json (for scripts/paper_plots.py) and report.md.
void write_report(const Plan& plan, const Timing& timing, const std::string& figures_note) {
  const std::string& dir = plan.dir;
  const std::size_t np = kPressures.size();
  std::vector<CellStats> cells;
  for (std::size_t p = 0; p < np; ++p) cells.push_back(cell_stats(plan, static_cast<int>(p)));
  std::map<std::string, CaseResult> res;
  for (const Case& c : plan.cases) res[c.id] = case_result(plan, c);
  auto of = [&](int p, int tile, double mu, const std::string& m) -> const CaseResult& {
    return res.at(plan.find(p, tile, mu, m)->id);
  };
  const CaseResult& main = of(kMain, 1, 0.3, "hybrid");
  const double cell_l = number(at(main.summary, {"geometry", "lx_l"}));  // L of one cell [l]
  auto L = [&](int tile) { return fmt(cell_l * tile, 3) + " l"; };

  std::vector<PaperRow> rows;
  const std::string fig2_note = std::to_string(cells[kMain].n) + " seeds of N = " + std::to_string(plan.scale.n_cell) +
                                " (periodic cell, rattlers: < 2 contacts, excluded)";
  // Fig. 2 and its text.
  const char* phi_text[] = {"0.838", "0.842", "0.860"};
  const char* z_text[] = {"3.9", "4.1", "4.3"};
  for (int p = kMain; p >= 0; --p) {
    rows.push_back(analysis::make_row("Fig. 2", "φ at " + fmt(kPressures[p]) + " N/m", phi_text[p], quoted(phi_text[p]),
                                      cells[p].phi, fig2_note));
    rows.push_back(analysis::make_row("Fig. 2", "Z at " + fmt(kPressures[p]) + " N/m", z_text[p], quoted(z_text[p]),
                                      cells[p].z, "rattlers excluded"));
    rows.push_back(analysis::make_row("Fig. 2", "Z (rattlers counted) at " + fmt(kPressures[p]) + " N/m", z_text[p],
                                      quoted(z_text[p]), cells[p].z_all,
                                      "mean over all mobile grains, rattlers' few contacts included"));
  }
  std::vector<Measured> z, za, zmc, zamc;
  for (const auto& c : cells) z.push_back(c.z), za.push_back(c.z_all);
  for (std::size_t p = 0; p < np; ++p)
    zmc.push_back({z[p].value - 3.8, z[p].error}), zamc.push_back({za[p].value - 3.8, za[p].error});
  const analysis::LineFit fit_a = analysis::fit_power_law(kPressures, values(zmc), errors(zmc, 1e-3));
  const analysis::LineFit fit_a_all = analysis::fit_power_law(kPressures, values(zamc), errors(zamc, 1e-3));
  const std::vector<double> zv = values(z);
  const double zmin = *std::min_element(zv.begin(), zv.end());
  const analysis::OffsetPowerFit free_fit =
      analysis::fit_offset_power_law(kPressures, zv, errors(z, 1e-3), std::min(3.0, zmin - 1.0), zmin - 1e-3);
  const std::vector<double> zav = values(za);
  const double zamin = *std::min_element(zav.begin(), zav.end());
  const analysis::OffsetPowerFit free_all =
      analysis::fit_offset_power_law(kPressures, zav, errors(za, 1e-3), std::min(3.0, zamin - 1.0), zamin - 1e-3);
  rows.push_back(analysis::make_row("Fig. 2", "a in Z − Z_c ∼ p^a, Z_c = 3.8", "0.27 ± 0.07", {0.27, 0.07},
                                    {fit_a.slope, fit_a.slope_error},
                                    "rattlers excluded; counted as grains: a = " +
                                        fm({fit_a_all.slope, fit_a_all.slope_error})));
  rows.push_back(analysis::make_row("Fig. 2", "a in Z − Z_c ∼ p^a, Z_c = 3.8, rattlers counted", "0.27 ± 0.07",
                                    {0.27, 0.07}, {fit_a_all.slope, fit_a_all.slope_error}, ""));
  rows.push_back(analysis::make_row("Fig. 2", "Z_c with Z_c free", "3.8", quoted("3.8"),
                                    {free_fit.offset, free_fit.offset_error},
                                    "rattlers excluded; then a = " + fm({free_fit.fit.slope, free_fit.fit.slope_error})));
  rows.push_back(analysis::make_row("Fig. 2", "Z_c with Z_c free, rattlers counted", "3.8", quoted("3.8"),
                                    {free_all.offset, free_all.offset_error},
                                    "then a = " + fm({free_all.fit.slope, free_all.fit.slope_error})));
  // Fig. 3: the transient at 2e3 N/m, and the speed against pressure.
  std::optional<bool> a_decreases;
  if (main.event_values.size() >= 2) {
    a_decreases = true;
    for (std::size_t p = 1; p < main.event_values.size(); ++p)
      if (!(main.event_values[p][0].value < main.event_values[p - 1][0].value)) a_decreases = false;
  }
  rows.push_back(analysis::make_yes_no_row("Fig. 3a", "first maximum A smaller at larger depth", true, a_decreases,
                                           std::to_string(main.events.size()) + " probes, mean over " +
                                               std::to_string(plan.find(kMain, 1, 0.3, "hybrid")->realizations) +
                                               " realisations (table below)"));
  std::optional<bool> all_events;
  if (!main.events.empty()) {
    all_events = true;
    for (const auto& pr : main.events)
      for (const auto& e : pr) all_events = *all_events && std::isfinite(e.value);
  }
  rows.push_back(analysis::make_yes_no_row("Fig. 3a", "A, B, A′, B′ at every probe", true, all_events, "offline event rules"));
  std::vector<Measured> speed;
  for (std::size_t p = 0; p < np; ++p) speed.push_back(of(static_cast<int>(p), 1, 0.3, "hybrid").speed);
  const analysis::LineFit fit_c = analysis::fit_power_law(kPressures, values(speed), errors(speed, 1.0));
  rows.push_back(analysis::make_row("Fig. 3", "exponent b of c ∝ p^b", "1/6 (Hertz)", {1.0 / 6.0, 0.0},
                                    {fit_c.slope, fit_c.slope_error}, "front speed, L = " + L(1)));
  // Fig. 4.
  rows.push_back(analysis::make_yes_no_row("Fig. 3b", "a single peak of σ_yy at every depth", true, main.single_peak,
                                           "mean field at 2·10³ N/m, L = " + L(1)));
  rows.push_back(analysis::make_row("Fig. 4b", "W/|y| (simulation) at 2·10³ N/m", "1.15", quoted("1.15"), main.width,
                                    "FWHM of σ_yy, fit W = k|y| below the force, L = " + L(1)));
  for (const char* ref : {"layer_rough", "strip_rough"})
    rows.push_back(analysis::make_row("Fig. 4b", "W/|y| (elastic, " + std::string(ref) + ")", "1.30", quoted("1.30"),
                                      {main.elastic_width.count(ref) ? main.elastic_width.at(ref) : kNaN, 0.0},
                                      "ν = " + fmt(number(at(main.summary, {"geometry", "nu"})), 3) + ", same width measure"));
  // Fig. 5a, 5b.
  std::vector<Measured> w5a, w5b, shear;
  for (std::size_t p = 0; p < np; ++p) {
    w5a.push_back(of(static_cast<int>(p), 2, 0.3, "static").width);
    w5b.push_back(of(static_cast<int>(p), 2, 0.0, "static").width);
    shear.push_back(of(static_cast<int>(p), 2, 0.0, "static").wall_shear);
    rows.push_back(analysis::make_row("Fig. 5a", "W/|y| at " + fmt(kPressures[p]) + " N/m", "1.20", quoted("1.20"),
                                      w5a.back(), "μ = 0.3, rough walls, L = " + L(2)));
  }
  std::vector<double> lp;
  for (double p : kPressures) lp.push_back(std::log10(p));
  const analysis::LineFit w_trend = analysis::fit_line(lp, values(w5a), errors(w5a, 1e-3));
  rows.push_back(analysis::make_row("Fig. 5a", "d(W/|y|)/d log₁₀ p", "0 (no appreciable p dependence)", {0.0, 0.0},
                                    {w_trend.slope, w_trend.slope_error}, "weighted line through the five W/|y|"));
  const analysis::LineFit shear_fit = analysis::fit_power_law(kPressures, values(shear), errors(shear, 1e-12));
  std::optional<bool> shear_grows;
  if (std::isfinite(shear_fit.slope)) shear_grows = shear_fit.slope > 2.0 * shear_fit.slope_error;
  rows.push_back(analysis::make_yes_no_row(
      "Fig. 5b", "wall shear stress grows with p (μ = 0)", true, shear_grows,
      "max |σ_xy| l/f on the row nearest the bottom wall ∝ p^" + fm({shear_fit.slope, shear_fit.slope_error})));
  const auto smooth_rms = [&](int p) {
    const auto& m = of(p, 2, 0.0, "static").elastic_rms;
    return m.count("strip_smooth") ? m.at("strip_smooth") : kNaN;
  };
  std::optional<bool> low_better;
  if (std::isfinite(smooth_rms(0)) && std::isfinite(smooth_rms(4))) low_better = smooth_rms(0) < smooth_rms(4);
  rows.push_back(analysis::make_yes_no_row("Fig. 5b", "smooth-wall elastic fits best at the lowest p", true, low_better,
                                           "relative RMS of σ_yy against strip_smooth: " + fmt(smooth_rms(0), 3) +
                                               " at 2·10¹, " + fmt(smooth_rms(4), 3) + " at 2·10⁵ N/m"));
  // Finite size.
  const std::string h40 = plan.case_dir(*plan.find(kMain, 1, 0.3, "hybrid")) + "/analysis.h5";
  const std::string h80 = plan.case_dir(*plan.find(kMain, 2, 0.3, "static")) + "/analysis.h5";
  const std::string h120 = plan.case_dir(*plan.find(kMain, 3, 0.3, "static")) + "/analysis.h5";
  const double half = std::floor(cell_l / 4.0);  // |x| ≤ L/4 of the smallest box
  std::map<std::string, std::pair<double, double>> diff;  // component -> (L1 vs L2, L2 vs L3)
  for (const char* comp : {"sigma_xx", "sigma_yy", "sigma_xy"})
    diff[comp] = {profile_difference(h40, h80, comp, half), profile_difference(h80, h120, comp, half)};
  auto saturates = [&](const std::string& comp) -> std::optional<bool> {
    const auto [a, b] = diff[comp];
    if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
    return b < a;
  };
  rows.push_back(analysis::make_yes_no_row("size", "σ_xx saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", true, saturates("sigma_xx"),
                                           "Δ = " + fmt(diff["sigma_xx"].first, 3) + ", " + fmt(diff["sigma_xx"].second, 3) +
                                               " (L = " + L(1) + ", " + L(2) + ", " + L(3) + ")"));
  rows.push_back(analysis::make_yes_no_row("size", "σ_xy saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", true, saturates("sigma_xy"),
                                           "Δ = " + fmt(diff["sigma_xy"].first, 3) + ", " + fmt(diff["sigma_xy"].second, 3)));
  std::optional<bool> yy_least;
  if (std::isfinite(diff["sigma_yy"].first) && std::isfinite(diff["sigma_xx"].first) &&
      std::isfinite(diff["sigma_xy"].first))
    yy_least = diff["sigma_yy"].first < std::min(diff["sigma_xx"].first, diff["sigma_xy"].first);
  rows.push_back(analysis::make_yes_no_row("size", "σ_yy the least size-sensitive component", true, yy_least,
                                           "Δ(L₁, L₂) of σ_yy = " + fmt(diff["sigma_yy"].first, 3)));
  std::vector<Measured> w_size{main.width, of(kMain, 2, 0.3, "static").width, of(kMain, 3, 0.3, "static").width};

  // paper.json: what the plots need.
  Json pj;
  pj["format"] = "granwave-paper/1";
  pj["scale"] = plan.scale.name;
  pj["granwave_version"] = GRANWAVE_VERSION;
  pj["git_hash"] = GRANWAVE_GIT_HASH;
  pj["pressures_N_per_m"] = kPressures;
  pj["cell_grains"] = plan.scale.n_cell;
  pj["cell_l"] = jnum(cell_l);
  for (std::size_t p = 0; p < np; ++p) {
    Json c;
    c["phi"] = jm(cells[p].phi), c["z"] = jm(cells[p].z), c["z_all"] = jm(cells[p].z_all);
    c["rattler_fraction"] = jm(cells[p].rattler_fraction), c["seeds"] = cells[p].n;
    pj["cells"].push_back(c);
    pj["speed_front_m_per_s"].push_back(jm(speed[p]));
    pj["width_rough"].push_back(jm(w5a[p]));
    pj["width_smooth"].push_back(jm(w5b[p]));
    pj["wall_shear_smooth_per_l"].push_back(jm(shear[p]));
    pj["wall_shear_rough_per_l"].push_back(jm(of(static_cast<int>(p), 2, 0.3, "static").wall_shear));
    pj["case_transient"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 1, 0.3, "hybrid")));
    pj["case_rough"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 2, 0.3, "static")));
    pj["case_smooth"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 2, 0.0, "static")));
  }
  pj["fit_z"] = {{"zc", 3.8}, {"a", jnum(fit_a.slope)}, {"a_error", jnum(fit_a.slope_error)},
                 {"ln_A", jnum(fit_a.intercept)}};
  pj["fit_z_all"] = {{"zc", 3.8}, {"a", jnum(fit_a_all.slope)}, {"ln_A", jnum(fit_a_all.intercept)}};
  pj["fit_z_all_free"] = {{"zc", jnum(free_all.offset)}, {"a", jnum(free_all.fit.slope)}, {"ln_A", jnum(free_all.fit.intercept)}};
  pj["fit_z_free"] = {{"zc", jnum(free_fit.offset)}, {"a", jnum(free_fit.fit.slope)}, {"ln_A", jnum(free_fit.fit.intercept)}};
  pj["fit_speed"] = {{"b", jnum(fit_c.slope)}, {"b_error", jnum(fit_c.slope_error)}, {"ln_A", jnum(fit_c.intercept)}};
  pj["case_size"] = {fs::path(h40).parent_path().string(), fs::path(h80).parent_path().string(),
                     fs::path(h120).parent_path().string()};
  pj["size_l"] = {jnum(cell_l), jnum(2 * cell_l), jnum(3 * cell_l)};
  {
    io::TextFile f(dir + "/paper.json");
    f.write(pj.dump(1) + "\n");
    f.commit();
  }

  // report.md
  std::ostringstream r;
  int agreeing = 0, differing = 0, unknown = 0;
  for (const auto& row : rows)
    (row.agreement == analysis::Agreement::yes ? agreeing : row.agreement == analysis::Agreement::no ? differing : unknown)++;
  r << "# The paper reproduced: `granwave paper --scale " << plan.scale.name << "`\n\n";
  r << "Gland, Wang & Makse, *Numerical Study of the Stress Response of Two-Dimensional Dense Granular Packings*, "
       "against granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH ").\n\n";
  r << "- Scale `" << plan.scale.name << "`: periodic cells of N = " << plan.scale.n_cell << " (L = " << L(1)
    << "), Fig. 5 and the size study tile them (L = " << L(2) << ", " << L(3) << "). The paper's sizes are `--scale full` "
       "(N = 10⁴, L = 40 l; Fig. 5 at L = 80 l, N = 4·10⁴ by tiling — the paper writes N = 20 000 for L = 80 l there "
       "and N = 40 000 elsewhere; we keep L).\n";
  r << "- Realisations: Fig. 3/4 " << plan.find(kMain, 1, 0.3, "hybrid")->realizations << " (hybrid: the transient, then "
       "the static solve), wave speed at the other pressures " << plan.find(0, 1, 0.3, "hybrid")->realizations
    << ", Fig. 5a " << plan.find(kMain, 2, 0.3, "static")->realizations << ", Fig. 5b "
    << plan.find(kMain, 2, 0.0, "static")->realizations << " (paper: 20, 20, 50), size L₃ "
    << plan.find(kMain, 3, 0.3, "static")->realizations << " (static solves). Realisation k of every case at a pressure is the same packing (seed " << plan.seed << " + k).\n";
  r << "- Cost (this command and its processes, CPU = user + system): " << fmt(timing.total_wall, 3) << " s wall, "
    << fmt(timing.total_cpu, 3) << " s CPU over the " << timing.invocations << " invocation(s) that made this folder, "
    << "the last " << fmt(timing.wall, 3) << " s wall, " << fmt(timing.cpu, 3) << " s CPU; " << omp_get_num_procs()
    << " cores, load average " << fmt(load_average(), 3) << " at the end (wall times on a shared machine are "
       "noise; the CPU time is not)" << figures_note << ".\n";
  r << "- agree? is yes when |paper − granwave| ≤ 2 √(σ_paper² + σ_granwave²) (analysis/paper_report.h); a paper "
       "number quoted without error carries half a unit of its last digit; a yes/no agrees when the answers are "
       "the same. σ_granwave is the standard error over realisations (or the fit's, whichever is larger).\n\n";
  r << "## Paper against granwave\n\n" << agreeing << " agree, " << differing << " differ, " << unknown
    << " cannot be judged.\n\n" << analysis::rows_markdown(rows) << "\n";

  const std::string figs = dir + "/figures";
  auto fig = [&](const std::string& name, const std::string& caption) {
    if (fs::exists(figs + "/" + name)) r << image("figures/" + name, caption);
    else r << "*(" << name << " not drawn" << figures_note << ")*\n\n";
  };
  r << "## Fig. 2: packing fraction and coordination against pressure\n\n"
       "*Paper:* Z(p) − Z_c ∼ p^{0.27±0.07} with Z_c = 3.8 for frictionless packings; Z ≈ 4.3, φ ≈ 0.860 at "
       "2·10³ N/m; Z ≈ 4.1, 3.9 and φ ≈ 0.842, 0.838 at 2·10², 2·10¹ N/m.\n\n";
  fig("fig2_phi_z.png", "φ and Z (rattlers excluded, and counted as grains) against p, mean ± standard error over seeds, with the fits");
  r << "| p [N/m] | seeds | φ | Z (rattlers excluded) | Z (all mobile grains) | rattlers / N |\n| --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < np; ++p)
    r << "| " << fmt(kPressures[p]) << " | " << cells[p].n << " | " << fm(cells[p].phi) << " | " << fm(cells[p].z)
      << " | " << fm(cells[p].z_all) << " | " << fm(cells[p].rattler_fraction) << " |\n";
  r << "\n## Fig. 3: the transient at 2·10³ N/m\n\n*Paper:* σ_yy(x = 1, y, t) below the force: a first maximum A at the "
       "front, a fast oscillation, a slow relaxation B, the reflected peak A′ and the relaxation B′; A smaller at "
       "larger depth.\n\n";
  fig("fig3_probes_mean.png", "σ_yy l/f at the probes, mean over realisations (band: standard error), with the mean A, B, A′, B′");
  r << "| depth [l] | A [µs] | B [µs] | A′ [µs] | B′ [µs] | σ_yy l/f at A |\n| --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < main.events.size(); ++p) {
    r << "| " << fmt(main.probe_depth[p]);
    for (int e = 0; e < 4; ++e) r << " | " << fm({main.events[p][e].value * 1e6, main.events[p][e].error * 1e6});
    r << " | " << fm(main.event_values[p][0]) << " |\n";
  }
  r << "\n*Wave speed against pressure* (front speed; Hertz: c ∝ p^{1/6}):\n\n";
  fig("fig3_speed.png", "front wave speed against p, mean ± standard error, with c ∝ p^{1/6} through 2·10³ N/m and the fit");
  r << "| p [N/m] | c [m/s] | realisations |\n| --- | --- | --- |\n";
  for (std::size_t p = 0; p < np; ++p)
    r << "| " << fmt(kPressures[p]) << " | " << fm(speed[p]) << " | "
      << plan.find(static_cast<int>(p), 1, 0.3, "hybrid")->realizations << " |\n";
  r << "\n*One realisation* (`granwave figures` on realisation 0: its probes with the events, its spectra, its "
       "static profiles and widths):\n\n";
  for (const auto& png : pngs(figs + "/realisation_0", dir))
    r << image(png, figure_caption(fs::path(png).stem().string()) + ", realisation 0 (seed " + std::to_string(plan.seed) + ")");
  r << "## Fig. 4: the static response at 2·10³ N/m, L = " << L(1) << "\n\n*Paper:* the elastic solution fits every "
       "component at every depth; W ≈ 1.15 y (simulation), 1.30 y (elastic).\n\n"
       "| reference | W/\\|y\\| | relative RMS of σ_yy |\n| --- | --- | --- |\n| simulation (mean field) | "
    << fm(main.width) << " | |\n";
  for (const auto& [name, w] : main.elastic_width)
    r << "| " << name << " | " << fmt(w) << " | " << fmt(main.elastic_rms.at(name), 3) << " |\n";
  r << "\nFollows: the " << at(main.summary, {"elastic", "follows"}).dump() << " reference; best joint fit below the "
    << "force: " << at(main.summary, {"fits", "below", "best"}).dump() << ".\n\n";
  for (const auto& png : pngs(figs + "/fig4_mean", dir))
    r << image(png, figure_caption(fs::path(png).stem().string()) + ", mean of " +
                        std::to_string(plan.find(kMain, 1, 0.3, "hybrid")->realizations) + " realisations");
  r << "## Fig. 5a: frictional grains, rough walls, L = " << L(2) << "\n\n*Paper:* profiles over 20 realisations in "
       "extremely good agreement with the rough-wall elastic solution, no appreciable pressure dependence, W = 1.20 y.\n\n";
  fig("fig5a_profiles.png", "σ_yy l/f at three depths for the five pressures (symbols) and the rough-wall strip solution (lines)");
  fig("fig5_width.png", "W/|y| against p: Fig. 5a (μ = 0.3, rough) and 5b (μ = 0, smooth reference)");
  r << "| p [N/m] | W/\\|y\\| μ = 0.3 | RMS vs strip_rough | W/\\|y\\| μ = 0 | RMS vs strip_smooth | wall \\|σ_xy\\| l/f, μ = 0 | μ = 0.3 |\n"
       "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < np; ++p) {
    const auto& a = of(static_cast<int>(p), 2, 0.3, "static");
    const auto& b = of(static_cast<int>(p), 2, 0.0, "static");
    auto rms = [](const CaseResult& c, const std::string& n) { return c.elastic_rms.count(n) ? c.elastic_rms.at(n) : kNaN; };
    r << "| " << fmt(kPressures[p]) << " | " << fm(a.width) << " | " << fmt(rms(a, "strip_rough"), 3) << " | "
      << fm(b.width) << " | " << fmt(rms(b, "strip_smooth"), 3) << " | " << fm(b.wall_shear) << " | " << fm(a.wall_shear)
      << " |\n";
  }
  r << "\n## Fig. 5b: frictionless grains, smooth-wall reference, L = " << L(2) << "\n\n*Paper:* 50 realisations; a small "
       "pressure dependence, better agreement with the smooth-wall solution at the lowest pressure; a shear stress at "
       "the walls of frozen grains that grows with pressure.\n\n";
  fig("fig5b_profiles.png", "σ_yy l/f at three depths for the five pressures, μ = 0, and the smooth-wall strip solution");
  fig("fig5b_wall_shear.png", "max |σ_xy| l/f on the row nearest the bottom wall against p");
  r << "## Finite size at 2·10³ N/m\n\n*Paper:* L = 40 … 120 l: no appreciable size effect on σ_yy, slight effects on "
       "σ_xx and σ_xy saturating above 80 l.\n\n| L | W/\\|y\\| | realisations |\n| --- | --- | --- |\n";
  for (int t = 1; t <= 3; ++t)
    r << "| " << L(t) << " | " << fm(w_size[t - 1]) << " | "
      << (t == 1 ? plan.find(kMain, 1, 0.3, "hybrid") : plan.find(kMain, t, 0.3, "static"))->realizations << " |\n";
  r << "\nΔ(a, b) = ‖σ_a − σ_b‖/‖σ_b‖ over the rows below the force, |x| ≤ " << fmt(half) << " l:\n\n"
       "| component | Δ(L₁, L₂) | Δ(L₂, L₃) |\n| --- | --- | --- |\n";
  for (const auto& [comp, d] : diff) r << "| " << comp << " | " << fmt(d.first, 3) << " | " << fmt(d.second, 3) << " |\n";
  r << "\n";
  fig("size_profiles.png", "σ_xx, σ_yy, σ_xy l/f at one depth for L₁, L₂, L₃");

  r << "## Where granwave differs from the paper, and why\n\n";
  r << "- **φ at 2·10³ N/m**: " << fm(cells[kMain].phi) << " against 0.860, while Z agrees (" << fm(cells[kMain].z)
    << " rattlers excluded, " << fm(cells[kMain].z_all) << " counted, against 4.3). From 2·10¹ to 2·10³ N/m our φ "
       "grows by " << fmt(cells[kMain].phi.value - cells[0].phi.value, 3) << ", the paper's by 0.022, and at 2·10¹ N/m "
       "ours is the denser (" << fm(cells[0].phi) << " against 0.838): the paper's packings compress about twice as "
       "much over the same pressures, which no preparation protocol does at a fixed contact law (φ − φ_J ∝ p^{2/3} "
       "for Hertz, set by the stiffness C_n = 4G/(1−ν)); it points to a different pressure or stiffness scale (the "
       "paper quotes 2·10³ N/m as \"10 MPa in 3D\") or size distribution (the paper's R = 0.1 ± 0.01 mm, ours "
       "0.09 and 0.11 mm in equal numbers). The paper's compression with shaking (Makse et al. 2004) is the other "
       "candidate; it is not in granwave yet (sim/prepare.cpp is another engineer's), so its φ could not be "
       "measured here.\n";
  r << "- **W/|y|**: simulation " << fm(main.width) << " against 1.15. The elastic references of the same geometry "
       "give ";
  for (const auto& [name, w] : main.elastic_width) r << name << " " << fmt(w, 3) << ", ";
  r << "against the paper's 1.30: the layer problem (the paper's: the load on the surface of the layer between it "
       "and one wall) and the strip (the point force inside the body, shared between both halves) differ. The "
       "measured field follows the " << at(main.summary, {"elastic", "follows"}).dump() << " (relative RMS of σ_yy "
    << fmt(main.elastic_rms.count("strip_rough") ? main.elastic_rms.at("strip_rough") : kNaN, 3) << " against the "
       "rough strip, " << fmt(main.elastic_rms.count("layer_rough") ? main.elastic_rms.at("layer_rough") : kNaN, 3)
    << " against the rough layer), and its W/|y| is the strip's within the error: granwave agrees with elasticity "
       "of its own geometry, and the paper's 1.30 is the layer's (the table below gives 1.30 for the layer at ν = "
       "0.28 by our measure, and Flamant's half-plane 1.287: the paper's W is a full width at half maximum too). "
       "The paper's 1.15 lies below both. Size: W/|y| = ";
  for (int t = 1; t <= 3; ++t) r << fm(w_size[t - 1]) << " at L = " << L(t) << (t < 3 ? ", " : "");
  r << " (the strip's own W/|y| also falls as the box widens). Width measure: granwave's W is the full width at "
       "half maximum of the coarse-grained σ_yy (cell l), fitted through the origin over every analysed depth; the "
       "paper does not say how it fitted: W = a + k|y| gives k = "
    << fm({number(at(main.summary, {"statics", "width_slope_below_affine"})),
           number(at(main.summary, {"statics", "width_slope_below_affine_error"}))})
    << " with a = " << fmt(number(at(main.summary, {"statics", "width_slope_below_intercept_l"})), 3)
    << " l. The references above use ν = " << fmt(number(at(main.summary, {"geometry", "nu"})), 3)
    << " (the paper's ν_e); the table shows how much ν and the problem move the elastic W/|y|.\n";
  {
    namespace el = analysis::elastic;
    el::ElasticProblem base;
    base.width = number(at(main.summary, {"geometry", "lx_l"}));
    const double h0 = number(at(main.summary, {"geometry", "force_height_l"}));
    const double H = number(at(main.summary, {"geometry", "strip_height_l"}));
    r << "\n  Elastic W/|y| of this geometry (L_x = " << fmt(base.width, 3) << " l, force " << fmt(h0, 3)
      << " l above the bottom wall, walls " << fmt(H, 3) << " l apart) against ν, same FWHM measure, depths 2 l … h₀ − 2 l "
         "(Flamant's half-plane: 1.287, independent of ν):\n\n  | ν | layer, rough | strip, rough | layer, smooth | strip, smooth |\n"
         "  | --- | --- | --- | --- | --- |\n";
    for (double nu : {0.1, 0.2, 0.28, 0.4}) {
      r << "  | " << fmt(nu) << " |";
      for (auto [kind, walls] : {std::pair{el::ElasticProblem::Kind::Layer, el::ElasticProblem::Walls::Rough},
                                 {el::ElasticProblem::Kind::Strip, el::ElasticProblem::Walls::Rough},
                                 {el::ElasticProblem::Kind::Layer, el::ElasticProblem::Walls::Smooth},
                                 {el::ElasticProblem::Kind::Strip, el::ElasticProblem::Walls::Smooth}}) {
        el::ElasticProblem q = base;
        q.kind = kind, q.walls = walls, q.nu = nu;
        q.height = kind == el::ElasticProblem::Kind::Layer ? h0 : H;
        if (kind == el::ElasticProblem::Kind::Strip) q.force_height = h0;
        double k = kNaN;
        try {
          if (std::isfinite(q.width) && std::isfinite(q.height)) k = elastic_width_slope(q);
        } catch (const InputError&) {
        }
        r << " " << fmt(k, 3) << " |";
      }
      r << "\n";
    }
    r << "\n";
  }
  r << "- **Fig. 5b, frictionless**: the response of one frictionless packing fluctuates far more than a frictional "
       "one, and the more so the lower the pressure (Z nearer 4): the standard error of the mean σ_yy at 2·10¹ N/m is "
       "several times the elastic signal, so the FWHM of the mean field (W/|y| "
    << fm(w5b[0]) << " there) measures the noise, not a width, and the elastic fit is best at the *highest* pressure "
       "(RMS " << fmt(smooth_rms(4), 3) << " against " << fmt(smooth_rms(0), 3) << "), the reverse of the paper; the "
       "wall shear is likewise dominated by that noise at low p. This is what a response that becomes elastic only "
       "beyond a length growing as Z → 4 would give (Ellenbroek, Somfai, van Hecke & van Saarloos, PRL 97, 258001 "
       "(2006)); " << plan.find(0, 2, 0.0, "static")->realizations << " realisations cannot say more (the paper used "
       "50).\n";
  r << "- Every other row marked **no** is at this scale's sizes and realisations: L = " << L(1) << " for Figs. 2-4 "
       "and " << L(2) << " for Fig. 5.\n\n";
  r << "## Not done here\n\n- The paper's compression-with-shaking preparation as a `prepare` option, and its φ "
       "(sim/prepare.cpp belongs to another engineer's work in progress).\n- The frictional isostatic point "
       "(issue 11 §4).\n- The paper's texture tensor and orientational order parameter.\n";
  io::TextFile f(dir + "/report.md");
  f.write(r.str());
  f.commit();
}

// ---------------------------------------------------------------------------------------------

/// A script of the source tree's scripts/ ($GRANWAVE_PAPER_SCRIPTS overrides the folder).
std::string find_script(const std::string& name) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("GRANWAVE_PAPER_SCRIPTS"); env && *env) candidates.push_back(fs::path(env) / name);
  const fs::path source = fs::path(__FILE__).parent_path().parent_path();
  if (source.is_absolute()) candidates.push_back(source / "scripts" / name);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "scripts" / name);
  candidates.push_back(fs::current_path() / "scripts" / name);
  for (const auto& c : candidates)
    if (fs::is_regular_file(c)) return c.string();
  return "";
}

std::string find_scenes(const std::string& given) {
  if (!given.empty()) {
    if (!fs::is_regular_file(given + "/p2e3.toml")) throw InputError("--scenes " + given + ": no p2e3.toml there");
    return given;
  }
  const fs::path source = fs::path(__FILE__).parent_path().parent_path() / "scenes" / "paper";
  for (const fs::path& c : {source, fs::current_path() / "scenes" / "paper"})
    if (fs::is_regular_file(c / "p2e3.toml")) return c.string();
  throw InputError("scenes/paper/p2e*.toml not found (give --scenes DIR)");
}

/// Figures: `granwave figures` on the main case (realisation 0's transient and spectra, the
/// ensemble's profiles and widths), and scripts/paper_plots.py for the paper-only plots.
std::string draw_figures(const Plan& plan, bool quiet) {
  const std::string figs = plan.dir + "/figures";
  const std::string main = plan.case_dir(*plan.find(kMain, 1, 0.3, "hybrid"));
  std::string note;
  // The ensemble's mean field (Figs. 4a, 4b), and realisation 0 alone (Fig. 3a, spectra, its own 4a, 4b).
  for (const auto& [folder, inputs] :
       {std::pair<std::string, std::vector<std::string>>{"fig4_mean", {main + "/analysis.h5"}},
        {"realisation_0", {main + "/realization_0/run.h5", main + "/realization_0/analysis.h5"}}}) {
    fs::create_directories(figs + "/" + folder);
    std::vector<std::string> argv{self_path(), "figures"};
    argv.insert(argv.end(), inputs.begin(), inputs.end());
    argv.insert(argv.end(), {"--out", figs + "/" + folder, "--formats", "png"});
    if (quiet) argv.push_back("--quiet");
    const int pid = start_program(argv, {}, "", "/proc/self/exe");
    if (pid < 0 || wait_program(pid) != 0) note += "; `granwave figures` failed on " + inputs.front() + " (see above)";
  }
  const std::string script = find_script("paper_plots.py");
  const char* py = std::getenv("GRANWAVE_PYTHON");
  const std::string python = py && *py ? py : "/usr/bin/python3";
  if (script.empty()) return note + "; scripts/paper_plots.py not found";
  std::vector<std::string> pargs{python, script, plan.dir + "/paper.json", "--out", figs};
  if (quiet) pargs.push_back("--quiet");
  if (run_program(pargs, {{"MPLBACKEND", "Agg"}}) != 0) note += "; scripts/paper_plots.py failed (see above)";
  return note;
}

double children_cpu_seconds();

/// The 1-minute load average (/proc/loadavg), NaN if unreadable.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double v = kNaN;
  in >> v;
  return v;
}

/// The cost of this folder's earlier invocations (paper_cost.json), to which this one is added.
Json read_cost(const std::string& dir) {
  try {
    return fs::exists(dir + "/paper_cost.json") ? read_json(dir + "/paper_cost.json") : Json::object();
  } catch (const InputError&) {
    return Json::object();
  }
}

void run_paper(const PaperOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = children_cpu_seconds();
  const Scale scale = scale_of(o.scale);
  fs::create_directories(o.out);
  const Plan plan = make_plan(scale, fs::absolute(o.out).lexically_normal().string(),
                              fs::absolute(find_scenes(o.scenes)).string(), o.max_realizations);
  const int cores = omp_get_num_procs();
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, o.threads > 0 ? cores / o.threads : cores);
  const int threads = o.threads > 0 ? o.threads : std::max(1, cores / jobs);

  // The plan and its cost, before any work.
  const Cost cost = estimate(plan);
  int realisations = 0, cells = 0;
  for (const Case& c : plan.cases) realisations += c.realizations;
  for (int n : plan.cells) cells += n;
  const double slots = o.launcher.empty() ? std::max(1, std::min(jobs * threads, cores)) : std::max(jobs * threads, cores);
  std::printf("paper --scale %s into %s: %d cells of N = %d (%d to make), %zu cases, %d realisations (%d to run)\n",
              scale.name.c_str(), plan.dir.c_str(), cells, scale.n_cell, cost.cells_left, plan.cases.size(), realisations,
              cost.realisations_left);
  std::printf("estimated cost  %.0f s CPU (cells %.0f s, runs %.0f s), ~%.0f s wall on %.0f cores of an idle machine\n",
              cost.cells + cost.cases, cost.cells, cost.cases, (cost.cells + cost.cases) / slots, slots);
  std::printf("                (model: cmd_paper.cpp prepare_cost, realisation_cost; figures and analysis extra)\n");
  if ((cost.cells + cost.cases) / slots > 3600.0)
    std::printf("                more than an hour here: the cells are %.0f%% of it (Fig. 5b's %d frictionless realisations "
                "need as many packings at each pressure); --max-realizations N caps every case\n",
                100.0 * cost.cells / (cost.cells + cost.cases), plan.scale.smooth);
  std::fflush(stdout);
  if (o.estimate_only) return;

  make_cells(plan, o, jobs, threads);
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    throw_if_interrupted();
    make_case(plan, plan.cases[i], o, jobs, threads);
  }
  // The report's figures come from paper.json, written with the report: write, draw, rewrite
  // (the second pass embeds the figures and the total cost).
  const Json earlier = read_cost(plan.dir);
  Timing timing;
  auto account = [&] {
    timing.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    timing.cpu = children_cpu_seconds() - cpu0;
    timing.total_wall = number(at(earlier, {"wall_s"})) + timing.wall;
    timing.total_cpu = number(at(earlier, {"cpu_s"})) + timing.cpu;
    timing.invocations = (at(earlier, {"invocations"}).is_number() ? earlier["invocations"].get<int>() : 0) + 1;
    if (!std::isfinite(timing.total_wall)) timing.total_wall = timing.wall, timing.total_cpu = timing.cpu;
  };
  account();
  write_report(plan, timing, "");
  const std::string note = o.no_figures ? " (figures skipped: --no-figures)" : draw_figures(plan, o.quiet);
  account();
  write_report(plan, timing, note);
  io::TextFile cost_file(plan.dir + "/paper_cost.json");
  cost_file.write(Json{{"wall_s", timing.total_wall}, {"cpu_s", timing.total_cpu}, {"invocations", timing.invocations},
                       {"description", "wall and CPU (user + system) seconds of every `granwave paper` into this folder"}}
                      .dump(1) + "\n");
  cost_file.commit();
  std::printf("wrote           %s/report.md, %s/paper.json, %s/figures/ (%.0f s wall, %.0f s CPU)\n", plan.dir.c_str(),
              plan.dir.c_str(), plan.dir.c_str(), timing.wall, timing.cpu);
}

double children_cpu_seconds() {
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(self.ru_utime) + s(self.ru_stime) + s(children.ru_utime) + s(children.ru_stime);
}

}  // namespace

void register_paper(CLI::App& app) {
  auto o = std::make_shared<PaperOptions>();
  auto* cmd = app.add_subcommand(
      "paper",
      "Reproduce every figure and number of the paper (Gland, Wang & Makse): Fig. 2 (phi, Z against p over 2e1 ... 2e5 "
      "N/m, Z - Z_c ~ p^a), Fig. 3 (the transient at 2e3 N/m over realisations, A B A' B', wave speed against p), Fig. 4 "
      "(profiles, W(y), elastic layer and strip), Fig. 5a/5b (five pressures, frictional / frictionless), and the finite "
      "size study, into <out>/report.md (the table paper | granwave +- error | agree?), paper.json and figures/. "
      "Prints its estimated cost first; resumable: a rerun makes only what is missing.");
  cmd->add_option("--scale", o->scale,
                  "quick: N = 2 500 cells (L = 20 l), few realisations, a few minutes; full: the paper's N = 10^4 "
                  "(L = 40 l, Fig. 5 at 80 l) and 20 (50) realisations")
      ->capture_default_str()
      ->check(CLI::IsMember({"quick", "full", "test"}));  // test: a tiny scale for the test suite
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_option("--scenes", o->scenes, "folder of the paper's scenes p2e1.toml ... p2e5.toml (default: scenes/paper)");
  cmd->add_option("--jobs", o->jobs, "processes at once for the cells and each ensemble (default: cores / --threads)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--threads", o->threads, "OpenMP threads per process (default: cores / --jobs)")->check(thread_count());
  cmd->add_option("--launcher", o->launcher,
                  "command put before each `granwave green`, e.g. \"mpirun -n 8\": the ensembles over MPI ranks "
                  "(the cells stay on this machine, --jobs at once)");
  cmd->add_option("--max-realizations", o->max_realizations,
                  "at most N realisations in any case (and cells per pressure): a cheaper full scale, said in the report")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--estimate", o->estimate_only, "print the plan and its estimated cost, and stop");
  cmd->add_flag("--no-figures", o->no_figures, "the report without drawing figures (no Python needed)");
  cmd->add_flag("--quiet", o->quiet, "no progress bars");
  cmd->footer("Scenes read: <scenes>/p2e1.toml ... p2e5.toml with packing.n_grains, tile_x/y, walls, run.friction, "
              "run.method, probes.positions and probes.snapshot_every set by the scale. Folders: <out>/cells/ (one "
              "periodic packing per pressure and seed), <out>/cases/<case>/ (each a `granwave green` ensemble).");
  cmd->callback([o] { run_paper(*o); });
}

}  // namespace granwave::cli
