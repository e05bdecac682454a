#pragma once
/// CPU seconds of the calling thread between calls: on a loaded machine they
/// still say where a single-threaded stage spends its time, where wall time
/// does not.
#include <ctime>

namespace granwave {

class Lap {
public:
  /// Seconds since the last call (the first: since construction).
  double operator()() {
    const double now = seconds();
    const double s = now - last_;
    last_ = now;
    return s;
  }

private:
  static double seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) +
           1e-9 * static_cast<double>(t.tv_nsec);
  }
  double last_ = seconds();
};

} // namespace granwave
