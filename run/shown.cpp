#include "run/shown.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

namespace granwave {

void Shown::print(const char *format, ...) const {
  if (quiet_)
    return;
  std::va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string text(static_cast<std::size_t>(std::max(n, 0)), '\0');
  std::vsnprintf(text.data(), text.size() + 1, format, again);
  va_end(again);
  if (out_.print)
    out_.print(text);
  else
    std::fputs(text.c_str(), stdout);
}

} // namespace granwave
