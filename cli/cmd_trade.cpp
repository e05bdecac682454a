// granwave trade: the speed/accuracy trade of a scene measured knob by knob: for each
// setting of a knob, from cheapest to most accurate, the cost of the run and its error against the
// knob's most accurate setting in W/y, the sigma_yy profile, the A and B times and the wave speed.
// Writes trade.h5, trade.md and (with matplotlib) trade.png; finished points are kept and skipped.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/analysis.h"
#include "analysis/ensemble.h"
#include "analysis/estimators.h"
#include "analysis/trade.h"
#include "io/trade_file.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "core/process.h"
#include "core/progress.h"
#include "run/scene.h"
#include "run/stages.h"
#include "cli/target_error.h"
#include "io/text_file.h"
#include "core/errors.h"

namespace granwave::cli {

namespace fs = std::filesystem;
using analysis::TradeMeasure;
using analysis::TradePoint;

namespace {

struct TradeOptions {
  CommonOptions common;
  bool quick = false;
  bool plot = true;
};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double load_average() {
  double l = 0.0;
  std::ifstream in("/proc/loadavg");
  in >> l;
  return l;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

/// The probe cells of `positions` (units of l) at a cell `factor` times larger: the same places in
/// metres, to the nearest cell, without repeats or the force's own cell.
std::string rescaled_probes(const std::string& positions, double factor) {
  std::string out;
  std::set<std::pair<int, int>> seen;
  for (const auto& c : parse_probes(positions)) {
    const std::pair<int, int> p{static_cast<int>(std::lround(c.ix / factor)), static_cast<int>(std::lround(c.iy / factor))};
    if ((p.first == 0 && p.second == 0) || !seen.insert(p).second) continue;
    out += (out.empty() ? "" : ";") + std::to_string(p.first) + "," + std::to_string(p.second);
  }
  return out;
}

/// A setting of a knob: its label and the scene overrides that make it.
struct Setting {
  std::string value;
  std::vector<std::string> sets;
};

/// What one run cost and gave.
struct Measured {
  double wall = 0.0, cpu = 0.0, steps = 0.0;  // [s], [s], [1]
  bool failed = false;
  std::string note;
  TradeMeasure m;
  analysis::ResponseField field;  // the static response (the ensemble's estimators read it)
  analysis::Geometry geometry;
  analysis::AnalysisOptions options;
};

/// FNV-1a of `text`: a folder name that is the same for the same run in every trade.
std::string fingerprint(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

class Sweep {
 public:
  Sweep(const Scene& scene, std::string dir) : scene_text_(resolved_scene_toml(scene)), dir_(std::move(dir)) {}

  Scene scene_with(const std::vector<std::string>& sets) const { return parse_scene(scene_text_, "trade scene", sets); }

  /// Prepares the packing of `scene` in `dir` unless there; returns its path and adds the cost.
  std::string packing(const Scene& scene, const std::string& dir, double& wall, double& cpu) {
    fs::create_directories(dir);
    const std::string path = dir + "/packing.h5";
    const std::string cost = dir + "/prepare_cost.txt";
    if (fs::exists(path) && fs::exists(cost)) {
      std::ifstream in(cost);
      double w = 0, c = 0;
      in >> w >> c;
      wall += w, cpu += c;
      return path;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    stage_prepare(scene, dir, true);
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), c = cpu_seconds() - c0;
    std::ofstream(cost) << std::setprecision(17) << w << " " << c << "\n";  // read back to the bit
    wall += w, cpu += c;
    return path;
  }

  /// Runs the scene with `sets` on `packing` and measures it, once: the same resolved scene on the
  /// same packing is the same run (its folder points/<fingerprint>), and a finished one is reused.
  Measured run(const std::vector<std::string>& sets, const std::string& packing_path) {
    const Scene scene = scene_with(sets);
    const std::string dir = dir_ + "/points/" + fingerprint(packing_path + "\n" + resolved_scene_toml(scene));
    const auto it = cache_.find(dir);
    if (it != cache_.end()) return it->second;
    fs::create_directories(dir);
    std::ofstream(dir + "/settings.txt") << packing_path << "\n" << resolved_scene_toml(scene);
    Measured r;
    const std::string done = dir + "/point.txt";
    if (fs::exists(done)) {
      std::ifstream in(done);
      int failed = 0;
      in >> r.wall >> r.cpu >> r.steps >> failed;
      r.failed = failed != 0;
      std::getline(in >> std::ws, r.note);
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      try {
        stage_run(scene, packing_path, dir, true);
      } catch (const NumericalError& e) {
        r.failed = true;
        r.note = e.what();
      } catch (const InputError& e) {
        r.failed = true;
        r.note = e.what();
      }
      r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.cpu = cpu_seconds() - c0;
      if (!r.failed) {
        const analysis::RunData d = analysis::read_run(dir + "/run.h5");
        for (const auto& e : d.events) r.steps = std::max(r.steps, static_cast<double>(e.step));
      }
      std::replace(r.note.begin(), r.note.end(), '\n', ' ');
      std::ofstream(done) << std::setprecision(17) << r.wall << " " << r.cpu << " " << r.steps << " " << (r.failed ? 1 : 0) << " " << r.note << "\n";
    }
    if (!r.failed) {
      const analysis::RunData d = analysis::read_run(dir + "/run.h5");
      const analysis::Analysis a =
          analysis::analyze_run(d, scene.analysis.elastic_nu, analysis::analysis_options(scene.events, d.info));
      r.m = analysis::trade_measure(a);
      r.field = d.field;
      r.geometry = a.geometry;
      r.options = a.options;
    }
    cache_[dir] = r;
    return r;
  }

  const std::string& dir() const { return dir_; }

 private:
  std::string scene_text_, dir_;
  std::map<std::string, Measured> cache_;
};

/// W/|y| of an ensemble of `runs` as green states it: analysis::static_estimates of their fields
/// (jackknife bias-corrected over them, for two or more) on the analysis of their mean field on
/// their mean geometry.
analysis::GroupEstimate ensemble_width(const std::vector<Measured>& runs) {
  std::vector<analysis::ResponseField> fields;
  analysis::Geometry g = runs.front().geometry;
  g.lx = g.force_height = g.strip_height = 0.0;
  for (const auto& r : runs) {
    fields.push_back(r.field);
    g.lx += r.geometry.lx / runs.size();
    g.force_height += r.geometry.force_height / runs.size();
    g.strip_height += r.geometry.strip_height / runs.size();
  }
  const analysis::StaticAnalysis s = analysis::analyze_static(analysis::average_fields(fields), g, runs.front().options);
  const analysis::Estimate w = analysis::static_estimates(fields, s, g).width_slope_below;
  return {w.value, w.error};
}

std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// The points of one knob whose settings all run on `packing`: errors against the last setting.
void sweep_knob(Sweep& sw, const std::string& knob, const std::vector<Setting>& settings,
                const std::vector<std::string>& base, const std::string& packing_path, std::vector<TradePoint>& out,
                Progress& bar, double& done, double total) {
  std::vector<Measured> ms;
  for (const auto& s : settings) {
    bar.update(done / total, knob + " = " + s.value);
    const auto sets = plus(base, s.sets);
    ms.push_back(sw.run(sets, packing_path));
    done += 1;
  }
  const Measured& ref = ms.back();
  for (std::size_t k = 0; k < settings.size(); ++k) {
    TradePoint p;
    p.knob = knob;
    p.value = settings[k].value;
    p.sets = settings[k].sets;
    p.cost_s = ms[k].wall;
    p.cpu_s = ms[k].cpu;
    p.steps = ms[k].steps;
    p.failed = ms[k].failed;
    p.note = ms[k].note;
    if (ref.failed) throw NumericalError("trade: the most accurate setting of " + knob + " failed: " + ref.note);
    if (!p.failed) p.error = analysis::trade_error(ms[k].m, ref.m);
    else {
      const double inf = std::numeric_limits<double>::infinity();
      p.error = {inf, inf, inf, inf, inf, {}, {}};
    }
    out.push_back(std::move(p));
  }
}

void write_markdown(const std::string& path, const std::vector<TradePoint>& pts, const io::TradeProvenance& prov,
                    bool plot) {
  io::TextFile f(path);
  f.printf("# The speed/accuracy trade of scene `%s` (seed %ld%s)\n\n", prov.scene_name.c_str(), prov.seed,
           prov.quick ? ", --quick" : "");
  f.printf("Per knob, from cheapest to most accurate, the other knobs at the scene's settings%s. Cost: wall and CPU "
           "time of the run (with the preparation where the knob changes the packing), measured at a 1-min load "
           "average of %.1f (start) to %.1f (end) on this machine: wall times are noise under load, CPU times and "
           "steps are the work. Errors are relative to the knob's most accurate setting (the last row, 0 by "
           "definition), except realizations: the estimate of n realisations against that of all of them (the "
           "last row), the RMS over disjoint groups of n, so bias and noise, with the groups' own stated standard "
           "error in brackets. `-`: the quantity does not exist (a static run has no transient; probes elsewhere).\n\n",
           prov.quick ? " (--quick: the transient knobs on hybrid runs)" : "", prov.load_start, prov.load_end);
  if (plot)
    f.printf("![trade](trade.png)\n\n*Relative error [1] against the CPU time of a point (all threads), one colour "
             "per knob, and the Pareto front over all knobs (grey steps), one panel per quantity: W/|y|, the sigma_yy "
             "profile (relative L2), the A and B times (the larger), the wave speed.*\n\n");
  std::string knob;
  auto e = [](double v) { return std::isfinite(v) ? fmt(v) : std::isinf(v) ? std::string("unstable") : std::string("-"); };
  for (const auto& p : pts) {
    if (p.knob != knob) {
      knob = p.knob;
      f.printf("\n## %s\n\n| value | wall [s] | CPU [s] | steps | W/y | sigma_yy profile | A times | B times | wave speed |\n"
               "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
               knob.c_str());
    }
    // Realisations: the measured error, and the stated one beside it.
    auto cell = [&](double measured, double stated) {
      return p.knob == "realizations" && std::isfinite(stated) ? e(measured) + " (stated " + fmt(stated) + ")" : e(measured);
    };
    f.printf("| %s | %s | %s | %.0f | %s | %s | %s | %s | %s |\n", p.value.c_str(), fmt(p.cost_s).c_str(),
             fmt(p.cpu_s).c_str(), p.steps, cell(p.error.width_slope, p.stated.width_slope).c_str(),
             cell(p.error.profile, p.stated.profile).c_str(), cell(p.error.a_time, p.stated.a_time).c_str(),
             cell(p.error.b_time, p.stated.b_time).c_str(), cell(p.error.speed, p.stated.speed).c_str());
  }
  f.commit();
}

/// scripts/trade_plot.py beside scripts/figures.py (the source tree, else beside the executable).
std::string find_plot_script() {
  const fs::path source = fs::path(__FILE__).parent_path().parent_path() / "scripts" / "trade_plot.py";
  if (fs::is_regular_file(source)) return source.string();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& p : {exe.parent_path() / "scripts" / "trade_plot.py", exe / "scripts" / "trade_plot.py"})
    if (fs::is_regular_file(p)) return p.string();
  return {};
}

void run_trade(const TradeOptions& o) {
  Scene scene = load_scene(o.common.input, o.common.sets);
  apply_threads(o.common, scene);
  CommonOptions oc = o.common;
  const std::string dir = oc.out.empty() ? output_dir(oc, scene, "") + "/trade" : output_dir(oc, scene, "");
  fs::create_directories(dir);
  lock_folder_for_process(dir, "trade");
  io::TradeProvenance prov{resolved_scene_toml(scene), scene.name, command_line(),
                                 static_cast<long>(scene.seed), o.quick, load_average(), 0.0,
                                 trade_dependencies(scene)};
  Sweep sw(scene, dir);
  const bool q = o.quick;
  // --quick measures the transient knobs on hybrid runs (the same transient, the final state by the
  // solve); the tolerances and the methods need the dynamics to equilibrium.
  const std::vector<std::string> base = q ? std::vector<std::string>{"run.method=\"hybrid\""} : std::vector<std::string>{};
  const std::vector<std::string> dynamic = {"run.method=\"dynamic\""};

  std::vector<std::pair<std::string, std::vector<Setting>>> knobs;
  auto values = [](const std::string& key, const std::vector<std::string>& vs) {
    std::vector<Setting> s;
    for (const auto& v : vs) s.push_back({v, {key + "=" + v}});
    return s;
  };
  knobs.push_back({"dt_safety", values("run.dt_safety", q ? std::vector<std::string>{"0.3", "0.2", "0.1", "0.05"}
                                                         : std::vector<std::string>{"0.3", "0.25", "0.2", "0.15", "0.1", "0.07", "0.05"})});
  std::vector<Setting> tol;
  for (const auto& [k, r] : std::vector<std::pair<std::string, std::string>>{
           {"1e-4", "1e-2"}, {"1e-6", "1e-4"}, {"1e-8", "1e-6"}, {"1e-9", "1e-7"}})
    tol.push_back({"KE " + k + ", residual " + r + " f", {"run.kinetic_tolerance=" + k, "run.residual_tolerance=" + r}});
  knobs.push_back({"tolerances", tol});
  knobs.push_back({"method", values("run.method", {"\"static\"", "\"linear\"", "\"hybrid\"", "\"dynamic\""})});
  knobs.push_back({"every", values("probes.every", q ? std::vector<std::string>{"50", "10", "1"}
                                                    : std::vector<std::string>{"100", "50", "20", "10", "5", "2", "1"})});
  std::vector<Setting> cell;
  for (double f : q ? std::vector<double>{3, 2, 1} : std::vector<double>{3, 2.5, 2, 1.5, 1})
    cell.push_back({fmt(f) + " l", {"probes.cell=" + fmt(f * scene.probes.cell),
                                    "probes.positions=\"" + rescaled_probes(scene.probes.positions, f) + "\""}});
  knobs.push_back({"cell", cell});
  // Realisations: 1, 2, 4, … against all; the groups of each count are disjoint, so the larger
  // counts have few (quick: 8 of 1, 4 of 2, 2 of 4).
  const int realisations = q ? 8 : 64;
  const std::vector<double> sizes = q ? std::vector<double>{1, 1.5} : std::vector<double>{1, 2, 3, 4};
  double total = 0;
  for (const auto& k : knobs) total += k.second.size();
  total += realisations + sizes.size();

  Progress bar("trade", !o.common.quiet);
  double done = 0;
  double prep_wall = 0, prep_cpu = 0;
  bar.update(0, "prepare");
  const std::string packing = sw.packing(scene, dir + "/packing", prep_wall, prep_cpu);
  std::vector<TradePoint> pts;
  // The tolerances act on the dynamics to equilibrium only; the methods are compared as they are.
  for (const auto& [knob, settings] : knobs)
    sweep_knob(sw, knob, settings, knob == "tolerances" ? plus(base, dynamic) : knob == "method" ? std::vector<std::string>{} : base,
               packing, pts, bar, done, total);

  // Realisations: seeds seed, seed + 1, …; the error of k of them is their estimate against that
  // of all of them (analysis::realisation_error), W/y estimated as green estimates it. Each costs
  // its preparation and its run.
  std::vector<Measured> reals;
  std::vector<double> real_wall, real_cpu;
  for (int k = 0; k < realisations; ++k) {
    bar.update(done / total, "realisation " + std::to_string(k + 1));
    double w = k == 0 ? prep_wall : 0, c = k == 0 ? prep_cpu : 0;
    std::vector<std::string> sets = plus(base, {"seed=" + std::to_string(scene.seed + k)});
    const std::string pk = k == 0 ? packing : sw.packing(sw.scene_with(sets), dir + "/realizations/" + std::to_string(k), w, c);
    const Measured m = sw.run(sets, pk);
    if (m.failed) throw NumericalError("trade: realisation " + std::to_string(k + 1) + " failed: " + m.note);
    reals.push_back(m);
    real_wall.push_back(w + m.wall);
    real_cpu.push_back(c + m.cpu);
    done += 1;
  }
  {
    std::vector<TradeMeasure> all;
    for (const auto& m : reals) all.push_back(m.m);
    const analysis::WidthEstimator width = [&reals](std::size_t first, std::size_t count) {
      return ensemble_width(std::vector<Measured>(reals.begin() + first, reals.begin() + first + count));
    };
    double w = 0, c = 0, s = 0;
    int k = 0;
    for (int n : analysis::realisation_counts(realisations)) {
      for (; k < n; ++k) w += real_wall[k], c += real_cpu[k], s += reals[k].steps;
      TradePoint p;
      p.knob = "realizations";
      p.value = std::to_string(n);
      p.sets = {};
      p.cost_s = w, p.cpu_s = c, p.steps = s;
      p.error = analysis::realisation_error(all, n, width, &p.stated);
      pts.push_back(std::move(p));
    }
  }
  // N: L the scene's times each factor (N ∝ L²), one packing each; the most accurate is the largest.
  {
    std::vector<Measured> ms;
    std::vector<double> wall, cpu;
    std::vector<Setting> settings;
    for (double f : sizes) {
      const long n = std::lround(scene.packing.n_grains * f * f);
      bar.update(done / total, "N = " + std::to_string(n));
      Setting s{std::to_string(n) + " (L x " + fmt(f) + ")", {"packing.n_grains=" + std::to_string(n)}};
      const auto sets = plus(base, s.sets);
      double w = 0, c = 0;
      const std::string pk = f == 1.0 ? packing : sw.packing(sw.scene_with(sets), dir + "/sizes/" + std::to_string(n), w, c);
      if (f == 1.0) w = prep_wall, c = prep_cpu;
      ms.push_back(sw.run(sets, pk));
      wall.push_back(w + ms.back().wall);
      cpu.push_back(c + ms.back().cpu);
      settings.push_back(s);
      done += 1;
    }
    for (std::size_t k = 0; k < ms.size(); ++k) {
      TradePoint p;
      p.knob = "N";
      p.value = settings[k].value;
      p.sets = settings[k].sets;
      p.cost_s = wall[k], p.cpu_s = cpu[k], p.steps = ms[k].steps;
      p.failed = ms[k].failed;
      p.note = ms[k].note;
      if (ms.back().failed) throw NumericalError("trade: the largest N failed: " + ms.back().note);
      if (!p.failed) p.error = analysis::trade_error(ms[k].m, ms.back().m);
      else {
        const double inf = std::numeric_limits<double>::infinity();
        p.error = {inf, inf, inf, inf, inf, {}, {}};
      }
      pts.push_back(std::move(p));
    }
  }
  bar.finish("measured " + std::to_string(pts.size()) + " points");
  prov.load_end = load_average();
  const std::string h5 = dir + "/trade.h5", md = dir + "/trade.md";
  io::write_trade(h5, pts, prov);
  write_markdown(md, pts, prov, o.plot);
  if (!o.common.quiet) std::printf("wrote           %s, %s\n", h5.c_str(), md.c_str());
  if (!o.plot) return;
  const std::string script = find_plot_script();
  if (script.empty() || ::access("/usr/bin/python3", X_OK) != 0) {
    warn("no plot: scripts/trade_plot.py or /usr/bin/python3 (matplotlib, h5py) not found");
    return;
  }
  const int rc = run_program({"/usr/bin/python3", script, h5, dir + "/trade.png"}, {{"MPLBACKEND", "Agg"}});
  if (rc != 0) warn("scripts/trade_plot.py failed (exit status " + std::to_string(rc) + "): no trade.png");
  else if (!o.common.quiet) std::printf("wrote           %s/trade.png\n", dir.c_str());
}

}  // namespace

void register_trade(CLI::App& app) {
  auto o = std::make_shared<TradeOptions>();
  auto* cmd = app.add_subcommand(
      "trade",
      "Measure the speed/accuracy trade of a scene: for each knob (run.dt_safety, the equilibrium tolerances, "
      "run.method, probes.every, the cell l to 3 l, the realisations, N), from cheapest to most accurate, the wall "
      "and CPU time [s] and the relative error against its most accurate setting in W/y, the sigma_yy profile "
      "(relative L2), the A and B times and the wave speed (realisations 1, 2, 4, ...: their estimate against that "
      "of all of them, bias and noise, beside their stated standard error). The scene's packing.n_grains, pressure, "
      "friction, walls, tile_x, tile_y, run.friction and method are recorded: --target-error refuses the table "
      "for a scene that differs in them. Writes trade.h5, "
      "trade.md and trade.png (error against time per knob) into <out> (default outputs/<name>/trade); points "
      "already measured there are reused.");
  cmd->add_option("scene", o->common.input, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--quick", o->quick,
                "fewer settings per knob, 8 realisations, L x 1 and 1.5, the transient knobs on hybrid runs: a few "
                "minutes on the default scene");
  cmd->add_flag("--no-plot", [o](std::int64_t) { o->plot = false; }, "skip trade.png");
  add_common_options(cmd, o->common);
  cmd->callback([o] { run_trade(*o); });
}

}  // namespace granwave::cli
