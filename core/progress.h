#pragma once
/// A progress bar with rate and ETA on stderr, for every long loop (DESIGN §6).
#include <chrono>
#include <string>

namespace granwave {

class Progress {
 public:
  explicit Progress(std::string label, bool enabled = true);
  /// Updates the bar: fraction done in [0, 1], and a short status (with units).
  void update(double fraction, const std::string& status = "");
  /// Prints a line above the bar (a stage finished, a warning).
  void note(const std::string& line);
  /// Ends the bar with a final status line.
  void finish(const std::string& status = "");

 private:
  std::string label_;
  bool enabled_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  double last_fraction_ = 0.0;
};

}  // namespace granwave
