#pragma once
/// The paper's values (Gland, Wang & Makse), read from scenes/paper/paper_values.json, the one
/// copy of them (built into the binary; scripts/paper_values.py reads the same file for the
/// figures). Each is a number as the paper writes it, or a statement without a number.
#include <map>
#include <string>

#include "analysis/paper_report.h"

namespace granwave::analysis {

/// What the paper's words make of a value.
enum class PaperKind {
  value,        ///< a number stated with '=' or with an error
  approximate,  ///< a number written with '≈' or '∼'
  bound,        ///< a claim without a number that bounds an effect ("no appreciable ...")
  statement     ///< a description, nothing to compare
};

/// One value of the paper.
struct PaperValue {
  std::string key;       ///< its name in the file ("phi_2e3")
  std::string quantity;  ///< what it is, with its unit
  std::string text;      ///< as the paper writes it ("0.860", "1/3", "no appreciable ...")
  PaperKind kind = PaperKind::value;
  std::string where;     ///< figure or section
  std::string quote;     ///< the paper's words
  /// The number with its error: the stated one, else half a unit of the last written digit
  /// (quoted_precision); a fraction "a/b" is exact. NaN value for a bound or statement.
  Measured measured;
  /// text, and " ± error" when the paper states one ("0.27 ± 0.07").
  std::string shown() const;
};

/// Every value of the file, by key.
using PaperValues = std::map<std::string, PaperValue>;

/// Parses a paper_values.json text; InputError naming the key if a value is malformed.
PaperValues parse_paper_values(const std::string& json_text);

/// The built-in values (scenes/paper/paper_values.json at configure time), parsed once.
const PaperValues& paper_values();
/// paper_values().at(key); InputError naming the key if it is not there.
const PaperValue& paper_value(const std::string& key);
/// The path of the file in the source tree, for the report to cite.
const char* paper_values_file();

}  // namespace granwave::analysis
