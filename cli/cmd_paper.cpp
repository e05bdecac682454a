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
//     final field: docs/commands/run.md); a case whose summary.json exists for the same command is
//     skipped, and green itself remakes only the missing realisations.
//  3. the report: cell statistics and case summaries gathered, compared with the paper
//     (analysis/paper_report.h), figures by `granwave figures` and scripts/paper_plots.py.
//
// The study is a library (studies/): paper_plan.* (scales, cases, cost), paper_run.* (cells and
// cases as subprocesses), paper_results.* (the numbers from their files), paper_findings.* (the
// fits and elastic widths derived from them), paper_report_md.* (paper.json and report.md),
// paper_study.* (the steps in turn, the figures, the folder's cost); here the command line, the
// folder's lock and what it prints.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "io/folder_lock.h"
#include "studies/paper_plan.h"
#include "studies/paper_study.h"

namespace granwave::cli {

namespace {

namespace fs = std::filesystem;
using namespace studies::paper;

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

void run_paper(const PaperOptions& o) {
  const Start start{std::chrono::steady_clock::now(), children_cpu_seconds()};
  const Scale scale = scale_of(o.scale);
  check_out_folder(o.out, "--out " + o.out, !o.estimate_only);  // an estimate writes nothing
  // Two `paper` runs in one folder would make the same cells and cases side by side; the second
  // is refused before it writes anything (an estimate writes nothing and needs no lock).
  std::optional<io::FolderLock> lock;
  if (!o.estimate_only) lock.emplace(fs::absolute(o.out).lexically_normal().string(), "paper");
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
  std::printf("                (model: paper_plan.cpp prepare_cost, realisation_cost; figures and analysis extra)\n");
  if ((cost.cells + cost.cases) / slots > 3600.0)
    std::printf("                more than an hour here: the cells are %.0f%% of it (Fig. 5b's %d frictionless realisations "
                "need as many packings at each pressure); --max-realizations N caps every case\n",
                100.0 * cost.cells / (cost.cells + cost.cases), plan.scale.smooth);
  std::fflush(stdout);
  if (o.estimate_only) return;

  const Timing timing = make_study(plan, {jobs, threads, o.launcher, o.quiet}, !o.no_figures, start);
  std::printf("wrote           %s/report.md, %s/paper.json, %s/figures/ (%.0f s wall, %.0f s CPU)\n", plan.dir.c_str(),
              plan.dir.c_str(), plan.dir.c_str(), timing.wall, timing.cpu);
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
  const Scale full = scale_of("full");  // the paper's cell and realisations (scenes/paper/paper_values.json)
  cmd->add_option("--scale", o->scale,
                  "quick: N = 2 500 cells (L = 20 l), few realisations, a few minutes; full: the paper's N = " +
                      std::to_string(full.n_cell) + " (Fig. 5 on 2 x 2 cells) and " + std::to_string(full.transient) +
                      " (" + std::to_string(full.smooth) + " frictionless) realisations")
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
