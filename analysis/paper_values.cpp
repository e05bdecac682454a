#include "analysis/paper_values.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "paper_values_json.h"
#include "core/errors.h"

namespace granwave::analysis {

namespace {

PaperKind kind_of(const std::string& key, const std::string& s) {
  if (s == "value") return PaperKind::value;
  if (s == "approximate") return PaperKind::approximate;
  if (s == "bound") return PaperKind::bound;
  if (s == "statement") return PaperKind::statement;
  throw InputError("paper value '" + key + "': kind '" + s + "' is none of value, approximate, bound, statement");
}

/// The number a text writes: a decimal with its precision, or an exact fraction "a/b".
Measured number_of(const std::string& key, const std::string& text, double stated_error) {
  double value = 0.0, error = 0.0;
  const std::size_t slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      value = std::stod(text.substr(0, slash)) / std::stod(text.substr(slash + 1));
    } else {
      error = quoted_precision(text);
      value = std::stod(text);
    }
  } catch (const std::exception&) {
    throw InputError("paper value '" + key + "': '" + text + "' is not a number");
  }
  if (std::isfinite(stated_error)) error = stated_error;
  return {value, error};
}

}  // namespace

std::string PaperValue::shown() const {
  if (kind == PaperKind::value && measured.error > 0.0 && text.find('/') == std::string::npos &&
      measured.error != quoted_precision(text)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", measured.error);
    return text + " ± " + buf;
  }
  return text;
}

PaperValues parse_paper_values(const std::string& json_text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("paper values: not JSON: ") + e.what());
  }
  if (!j.contains("values") || !j["values"].is_object()) throw InputError("paper values: no object 'values'");
  PaperValues out;
  for (const auto& [key, v] : j["values"].items()) {
    PaperValue p;
    p.key = key;
    try {
      p.quantity = v.at("quantity").get<std::string>();
      p.text = v.at("text").get<std::string>();
      p.kind = kind_of(key, v.at("kind").get<std::string>());
      p.where = v.at("where").get<std::string>();
      p.quote = v.at("quote").get<std::string>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError("paper value '" + key + "': " + e.what());
    }
    const double stated = v.contains("error") ? v["error"].get<double>() : std::numeric_limits<double>::quiet_NaN();
    p.measured = p.kind == PaperKind::bound || p.kind == PaperKind::statement
                     ? Measured{std::numeric_limits<double>::quiet_NaN(), 0.0}
                     : number_of(key, p.text, stated);
    out.emplace(key, std::move(p));
  }
  return out;
}

const PaperValues& paper_values() {
  static const PaperValues values = parse_paper_values(kGranwavePaperValuesJson);
  return values;
}

const PaperValue& paper_value(const std::string& key) {
  const auto& all = paper_values();
  const auto it = all.find(key);
  if (it == all.end()) throw InputError("paper value '" + key + "' is not in " GRANWAVE_PAPER_VALUES_FILE);
  return it->second;
}

const char* paper_values_file() { return GRANWAVE_PAPER_VALUES_FILE; }

}  // namespace granwave::analysis
