#pragma once
/// The files of an analysis together: analysis.h5 (its content filled here, written by
/// io/analysis_file.h), summary.json and report.md.
#include <string>
#include <vector>

#include "analysis/analysis.h"

namespace granwave::analysis {

/// Writes <dir>/analysis.h5 (and analysis.xdmf describing it for ParaView), <dir>/summary.json and
/// <dir>/report.md as one result set (io::ResultSet: all four replace an earlier analysis together
/// or none does), under the folder's lock (io::FolderLock). Returns the paths of the three.
std::vector<std::string> write_analysis(const Analysis& analysis, const std::string& dir);

}  // namespace granwave::analysis
