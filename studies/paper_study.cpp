// `granwave paper`'s study from its plan to its report, and the cost of the folder.
#include "studies/paper_study.h"

#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/interrupt.h"
#include "core/process.h"
#include "io/text_file.h"
#include "studies/paper_results.h"

namespace granwave::studies::paper {

namespace {

namespace fs = std::filesystem;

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

/// The cost of this folder's earlier invocations (paper_cost.json), to which this one is added.
Json read_cost(const std::string& dir) {
  try {
    return fs::exists(dir + "/paper_cost.json") ? read_json(dir + "/paper_cost.json") : Json::object();
  } catch (const InputError&) {
    return Json::object();
  }
}

}  // namespace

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

double children_cpu_seconds() {
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(self.ru_utime) + s(self.ru_stime) + s(children.ru_utime) + s(children.ru_stime);
}

Timing make_study(const Plan& plan, const Workers& workers, bool figures, const Start& start) {
  make_cells(plan, workers);
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    throw_if_interrupted();
    make_case(plan, plan.cases[i], workers);
  }
  // The report's figures come from paper.json, written with the report: write, draw, rewrite
  // (the second pass embeds the figures and the total cost).
  const Json earlier = read_cost(plan.dir);
  Timing timing;
  auto account = [&] {
    timing.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start.wall).count();
    timing.cpu = children_cpu_seconds() - start.cpu;
    timing.total_wall = number(at(earlier, {"wall_s"})) + timing.wall;
    timing.total_cpu = number(at(earlier, {"cpu_s"})) + timing.cpu;
    timing.invocations = (at(earlier, {"invocations"}).is_number() ? earlier["invocations"].get<int>() : 0) + 1;
    if (!std::isfinite(timing.total_wall)) timing.total_wall = timing.wall, timing.total_cpu = timing.cpu;
  };
  account();
  write_report(plan, timing, "");
  const std::string note = figures ? draw_figures(plan, workers.quiet) : " (figures skipped: --no-figures)";
  account();
  write_report(plan, timing, note);
  io::TextFile cost_file(plan.dir + "/paper_cost.json");
  cost_file.write(Json{{"wall_s", timing.total_wall}, {"cpu_s", timing.total_cpu}, {"invocations", timing.invocations},
                       {"description", "wall and CPU (user + system) seconds of every `granwave paper` into this folder"}}
                      .dump(1) + "\n");
  cost_file.commit();
  return timing;
}

}  // namespace granwave::studies::paper
