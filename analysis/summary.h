#pragma once
/// summary.json: the numbers a script wants, and their documentation.
#include <string>

#include "analysis/analysis.h"
#include "analysis/json.h"

namespace granwave::analysis {

/// The numbers a script wants; keys carry their unit as a suffix (documented by summary_docs()).
Json summary_json(const Analysis& analysis);
/// The `summary.json` documentation section (Markdown) that report_markdown() ends with.
std::string summary_docs();

}  // namespace granwave::analysis
