#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace granwave {

namespace {
std::string format_seconds(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) / 60) % 60);
  return buf;
}
}  // namespace

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), tty_(isatty(fileno(stderr))) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::update(double fraction, const std::string& status) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  // A terminal gets a live bar; a log file gets a line every 5 s at most.
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.2 : 5.0) && fraction < 1.0) return;
  last_ = now;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 1e-6 ? elapsed * (1.0 - fraction) / fraction : NAN;
  const int width = 24, filled = static_cast<int>(fraction * width);
  std::string bar(filled, '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "%s%s [%s] %5.1f%% elapsed %s ETA %s %s%s", tty_ ? "\r\033[K" : "", label_.c_str(), bar.c_str(),
               100.0 * fraction, format_seconds(elapsed).c_str(), format_seconds(eta).c_str(), status.c_str(),
               tty_ ? "" : "\n");
  std::fflush(stderr);
  last_fraction_ = fraction;
}

void Progress::note(const std::string& line) {
  if (!enabled_) return;
  std::fprintf(stderr, "%s%s: %s\n", tty_ ? "\r\033[K" : "", label_.c_str(), line.c_str());
}

void Progress::finish(const std::string& status) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s: done in %s %s\n", tty_ ? "\r\033[K" : "", label_.c_str(), format_seconds(elapsed).c_str(),
               status.c_str());
}

}  // namespace granwave
