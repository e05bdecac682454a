#pragma once
/// report.md: the analysis for a person to read.
#include <string>

#include "analysis/analysis.h"

namespace granwave::analysis {

/// The human report (Markdown), ending with the documentation of summary.json.
std::string report_markdown(const Analysis& analysis);
/// Which of the three wave speeds to quote and when they agree (report.md; README "Outputs").
std::string wave_speed_guidance();

}  // namespace granwave::analysis
