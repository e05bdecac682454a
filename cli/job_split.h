#pragma once
/// How `green` spreads its realisations over a machine's cores.
namespace granwave::cli {

/// `jobs` processes at once, each with `threads` OpenMP threads, so that jobs x threads <= cores
/// unless both were given.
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
