#pragma once
/// Numbers in messages and in report.md.
#include <cmath>
#include <cstdio>
#include <string>

namespace granwave::analysis::detail {

/// A number for humans: %.*g, "n/a" when not finite.
inline std::string num(double v, int precision = 4) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

/// value ± error (the error to 2 digits); the value alone when the error is not finite, "n/a"
/// when the value is not.
inline std::string pm(double v, double e, int precision = 4) {
  if (!std::isfinite(v) || !std::isfinite(e)) return num(v, precision);
  return num(v, precision) + " ± " + num(e, 2);
}

}  // namespace granwave::analysis::detail
