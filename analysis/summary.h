#pragma once
/// summary.json: the numbers a script wants, and their documentation. The document is an
/// nlohmann::ordered_json (keys in the order written); NaN and ±inf, which JSON cannot hold, are
/// written as null (nlohmann's serialiser does so).
#include <nlohmann/json_fwd.hpp>

#include <string>

#include "analysis/analysis.h"

namespace granwave::analysis {

/// The numbers a script wants; keys carry their unit as a suffix (documented by summary_docs()).
nlohmann::ordered_json summary_json(const Analysis& analysis);
/// The text of summary.json: summary_json() indented by 2, ending with a newline. Bytes that are
/// not UTF-8 (a file name, a scene name) become U+FFFD, so the text is always valid JSON.
std::string summary_text(const Analysis& analysis);
/// The `summary.json` documentation section (Markdown) that report_markdown() ends with.
std::string summary_docs();

}  // namespace granwave::analysis
