// Making the plan of `granwave paper`: its cells and cases as subprocesses of this binary.
#include "studies/paper_run.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/process.h"
#include "core/progress.h"
#include "run/scene.h"
#include "io/packing_io.h"
#include "io/text_file.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "sim/prepare.h"

namespace granwave::studies::paper {

namespace fs = std::filesystem;

namespace {

/// Runs the commands `jobs` at a time, each with its output in its log; the first failure's exit
/// code ends the command once the others finished (a rerun makes only what is missing).
void run_tasks(const std::vector<ProcessTask>& tasks, int jobs, Progress& bar) {
  std::size_t done = 0;
  int first_code = 0;
  std::string first_failure;
  ProcessEvents on;
  on.ended = [&](std::size_t i, int code, double, bool stopping) {
    const ProcessTask& t = tasks[i];
    ++done;
    if (code != 0 && !stopping && first_code == 0) first_code = code, first_failure = t.label + " (log: " + t.log + ")";
    bar.update(static_cast<double>(done) / tasks.size(), std::to_string(done) + "/" + std::to_string(tasks.size()) +
                                                             " " + t.label + (code == 0 ? "" : " failed"));
  };
  run_processes(tasks, jobs, on);
  if (first_code == exit_code::bad_input) throw InputError(first_failure + " failed");
  if (first_code != 0) throw NumericalError(first_failure + " failed with exit code " + std::to_string(first_code));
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
  pk.stats.outer_iterations = phases.outer_iterations;
  keep_phase_record(pk.stats, phases);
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

}  // namespace

void make_cells(const Plan& plan, const Workers& w) {
  // Seed by seed across the pressures: an interrupted run then has every pressure's first seeds.
  std::vector<ProcessTask> tasks;
  const int most = *std::max_element(plan.cells.begin(), plan.cells.end());
  for (int k = 0; k < most; ++k)
    for (std::size_t p = 0; p < kPressures.size(); ++p) {
      if (k >= plan.cells[p]) continue;
      const std::string path = plan.cell_path(static_cast<int>(p), k);
      if (fs::exists(path)) continue;
      const std::string dir = fs::path(path).parent_path().string();
      fs::create_directories(dir);
      ProcessTask t{{self_path(), "prepare", plan.scene_path(static_cast<int>(p)), "--out", dir, "--threads",
                     std::to_string(w.threads), "--quiet"},
                    dir + "/prepare.log", kPressureNames[p] + " seed " + std::to_string(plan.seed + k)};
      for (const auto& s : cell_sets(plan, k)) t.argv.insert(t.argv.end(), {"--set", s});
      tasks.push_back(std::move(t));
    }
  if (tasks.empty()) return;
  Progress bar("paper cells", !w.quiet);
  bar.note(std::to_string(tasks.size()) + " periodic cells of " + std::to_string(plan.scale.n_cell) + " grains, " +
           std::to_string(w.jobs) + " at a time with " + std::to_string(w.threads) + " threads each");
  run_tasks(tasks, w.jobs, bar);
  bar.finish(std::to_string(tasks.size()) + " cells prepared");
}

void make_case(const Plan& plan, const Case& c, const Workers& w) {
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
  std::istringstream launcher(w.launcher);
  for (std::string w; launcher >> w;) argv.push_back(w);
  argv.push_back(self_path());
  argv.insert(argv.end(), args.begin(), args.end());
  if (w.launcher.empty()) argv.insert(argv.end(), {"--jobs", std::to_string(w.jobs)});
  argv.insert(argv.end(), {"--threads", std::to_string(w.threads)});
  if (w.quiet) argv.push_back("--quiet");
  if (!w.quiet) std::printf("paper: %s (%d realisations, %s)\n", c.id.c_str(), c.realizations, c.method.c_str());
  std::fflush(stdout);
  // This very binary (/proc/self/exe, even if a rebuild replaced the file), or the launcher found
  // on PATH, which is then given this binary's path.
  const int pid = start_program(argv, {{"OMP_WAIT_POLICY", "PASSIVE"}}, "",
                                w.launcher.empty() ? "/proc/self/exe" : on_path(argv.front()));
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

}  // namespace granwave::studies::paper
