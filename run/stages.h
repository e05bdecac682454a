#pragma once
/// The pipeline stages as library functions, so `green` and `trade` can chain them (DESIGN §1).
/// Each reads only the files of the stage before and writes its own atomically; each returns the
/// path it wrote, and shows its work through a StageOutput (cli/ draws a progress bar from it).
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "probes/coarse_grain.h"
#include "run/run_loop.h"
#include "run/scene.h"

namespace granwave {

/// Where a stage shows its work; any may be empty. Nothing is shown when the stage is quiet.
struct StageOutput {
  std::function<void(const std::string& text)> print;  ///< summary lines, each with its '\n'; empty: stdout
  std::function<void(const std::string& line)> note;   ///< a line above the progress bar
  std::function<void(double fraction, const std::string& status)> update;  ///< the bar: done in [0, 1]
  std::function<void(const std::string& status)> finish;                   ///< the bar ends
};

/// How `prepare` comes by its packing.
struct PrepareFlags {
  /// Import this packing (CSV, packing.h5, LAMMPS data file NAME.data) instead of preparing one.
  std::string from;
  bool csv = false;                    ///< also write <dir>/packing.csv
  bool allow_material_change = false;  ///< `from` a packing.h5 of another material: the scene's
};

/// The engine options of a run's spec: friction, timestep or dt_safety, damping, dashpot.
EngineOptions engine_options(const RunSpec& rs);

/// prepare: writes <dir>/packing.h5 for the scene (its seed), or of the packing `flags.from`.
/// Prints the statistics unless quiet.
std::string stage_prepare(const Scene& scene, const std::string& dir, bool quiet, const PrepareFlags& flags = {},
                          const StageOutput& output = {});

/// How `run` treats what it finds: `resume` continues from the run's resume file
/// (RunRecorder::resume_source); a packing.h5 of another material is refused unless
/// `allow_material_change`.
struct RunFlags {
  bool resume = false;
  bool allow_material_change = false;
  std::vector<std::pair<std::string, std::string>> attributes;  ///< text root attributes of run.h5
  TestInterrupt test_interrupt;  ///< tests only: a deterministic interrupt
};
/// run: reads a packing (.h5 or .csv), records the transient into <dir>/run.h5 and
/// <dir>/events.jsonl. Throws NumericalError (exit 3) if the run is unstable, Interrupted (130).
/// Prints its summary unless quiet.
std::string stage_run(const Scene& scene, const std::string& packing_path, const std::string& dir, bool quiet,
                      const RunFlags& flags = {}, const StageOutput& output = {});
/// The probe cells of key probes.positions ("x,y;x,y", units of l from the force); InputError
/// naming the key.
std::vector<probes::CellIndex> parse_probes(const std::string& text);

}  // namespace granwave
