#pragma once
/// A stage's output as its pieces use it (run/stages.h's StageOutput): nothing
/// at all when quiet.
#include <string>

#include "run/stages.h"

namespace granwave {

/// A stage's output as its pieces use it: nothing at all when quiet.
class Shown {
public:
  Shown(const StageOutput &out, bool quiet) : out_(out), quiet_(quiet) {}
  bool quiet() const { return quiet_; }
  /// Summary text, formatted as by printf.
  void print(const char *format, ...) const
      __attribute__((format(printf, 2, 3)));
  void note(const std::string &line) const {
    if (!quiet_ && out_.note)
      out_.note(line);
  }
  void update(double fraction, const std::string &status) const {
    if (!quiet_ && out_.update)
      out_.update(fraction, status);
  }
  void finish(const std::string &status = "") const {
    if (!quiet_ && out_.finish)
      out_.finish(status);
  }

private:
  const StageOutput &out_;
  bool quiet_;
};

} // namespace granwave
