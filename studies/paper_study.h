#pragma once
/// `granwave paper`'s study from its plan to its report: the cells and cases made (paper_run.h),
/// then the report written, the figures drawn and the report written again with them, and the
/// folder's cost kept in paper_cost.json. cli/cmd_paper.cpp parses the flags and prints.
#include <chrono>
#include <string>

#include "studies/paper_plan.h"
#include "studies/paper_report_md.h"
#include "studies/paper_run.h"

namespace granwave::studies::paper {

/// The folder of the paper's scenes p2e1.toml ... p2e5.toml: `given` (InputError without a
/// p2e3.toml there), else the source tree's scenes/paper, else ./scenes/paper.
std::string find_scenes(const std::string& given);

/// CPU seconds (user + system) of this process and of its children that were waited for.
double children_cpu_seconds();

/// When the command started, to account its cost from.
struct Start {
  std::chrono::steady_clock::time_point wall;
  double cpu = 0;  // [s] children_cpu_seconds() then
};

/// Makes what the plan lacks, then report.md and paper.json, the figures unless `figures` is
/// false, the report again with them and the total cost, and paper_cost.json; returns the cost.
Timing make_study(const Plan& plan, const Workers& workers, bool figures, const Start& start);

}  // namespace granwave::studies::paper
