#pragma once
/// The pipeline stages as functions, so `green` can chain them (DESIGN §1). Each reads only the
/// files of the stage before and writes its own atomically; each returns the path it wrote.
#include <string>
#include <utility>
#include <vector>

#include "run/scene.h"
#include "probes/coarse_grain.h"

namespace granwave::cli {

/// prepare: writes <dir>/packing.h5 for the scene (its seed). Prints the statistics unless quiet.
std::string stage_prepare(const Scene& scene, const std::string& dir, bool quiet);
/// run: reads a packing (.h5 or .csv), records the transient into <dir>/run.h5 and
/// <dir>/events.jsonl. Throws NumericalError (exit 3) if the run is unstable, Interrupted (130).
/// How `run` treats what it finds: `resume` continues from the run's resume file
/// (RunRecorder::resume_source); a packing.h5 of another material is refused unless
/// `allow_material_change`.
struct RunFlags {
  bool resume = false;
  bool allow_material_change = false;
  std::vector<std::pair<std::string, std::string>> attributes;  ///< text root attributes of run.h5
};
std::string stage_run(const Scene& scene, const std::string& packing_path, const std::string& dir, bool quiet,
                      const RunFlags& flags = {});
/// The probe cells of key probes.positions ("x,y;x,y", units of l from the force); InputError
/// naming the key.
std::vector<probes::CellIndex> parse_probes(const std::string& text);

}  // namespace granwave::cli

namespace granwave::cli {

/// How `green` spreads its realisations over a machine's cores: `jobs` processes at once, each
/// with `threads` OpenMP threads, so that jobs x threads <= cores unless both were given.
struct JobSplit {
  int jobs = 1;
  int threads = 1;
};
/// `jobs` (--jobs) and `threads` (--threads or the scene's) of 0 mean "choose": jobs = cores /
/// threads (at least 1) when threads are given, else one job per core; never more jobs than
/// realisations, nor more than max_jobs(cores); then threads = cores / jobs (at least 1) when not
/// given.
JobSplit split_cores(int cores, int realizations, int jobs, int threads);
/// The most processes `green --jobs` starts on `cores` cores: 4 x the cores, as --threads allows
/// (more would only share the cores, each with its own packing in memory).
int max_jobs(int cores);

}  // namespace granwave::cli
