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

}  // namespace granwave::analysis::detail
