#pragma once
/// Making `granwave paper`'s plan: the cells by `granwave prepare` and the cases by `granwave
/// green`, each a subprocess of this binary, resumable (what exists is not made again).
#include <string>

#include "studies/paper_plan.h"

namespace granwave::studies::paper {

/// How the work is spread over the machine.
struct Workers {
  int jobs = 1;          // processes at once (cells, and green's --jobs)
  int threads = 1;       // OpenMP threads per process
  std::string launcher;  // e.g. "mpirun -n 4": put before each `granwave green`
  bool quiet = false;    // no progress bars
};

/// Prepares the plan's missing cells, `jobs` at a time.
void make_cells(const Plan& plan, const Workers& w);

/// Runs case `c`'s ensemble unless it finished with the same command; its realisations' packings
/// are derived from the cells first.
void make_case(const Plan& plan, const Case& c, const Workers& w);

}  // namespace granwave::studies::paper
