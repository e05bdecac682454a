#pragma once
/// `granwave paper`'s report: its findings (paper_findings.h) against the paper, into
/// <out>/paper.json (for scripts/paper_plots.py) and <out>/report.md.
#include <string>

#include "studies/paper_plan.h"

namespace granwave::studies::paper {

/// The cost of making the folder, as the report states it.
struct Timing {
  double wall = 0, cpu = 0;              // [s] this command and its children (user + system)
  double total_wall = 0, total_cpu = 0;  // [s] every invocation into this folder, this one included
  int invocations = 0;
};

/// Gathers the findings of every cell and case, writes paper.json and report.md.
void write_report(const Plan& plan, const Timing& timing, const std::string& figures_note);

}  // namespace granwave::studies::paper
