#pragma once
/// When the run loop calls an observer (HOOMD's Trigger): a rule on the step just taken and the
/// simulated time, or on the wall time between steps. A step trigger also names the next step at
/// which it can fire, so the loop takes the steps up to it in one call of the engine.
#include <chrono>
#include <limits>

namespace granwave {

/// Every `period`-th step (the step count divisible by it), while the simulated time is at most
/// `before` [s] (by default always).
class Periodic {
 public:
  explicit Periodic(long period, double before = std::numeric_limits<double>::infinity())
      : period_(period), before_(before) {}
  /// Fires after step `step`, at simulated time `time` [s].
  bool operator()(long step, double time) const { return step % period_ == 0 && time <= before_; }
  /// The first step from `step` on that is a multiple of the period (the time is not known yet).
  long next(long step) const { return (step + period_ - 1) / period_ * period_; }

 private:
  long period_;   // [steps], >= 1
  double before_; // [s]
};

/// Once `seconds` of wall time have passed since it was made or its observer last ran; never
/// when `seconds` is 0. Looked at between whole steps, where a resume continues.
class WallClock {
 public:
  using clock = std::chrono::steady_clock;
  explicit WallClock(double seconds) : seconds_(seconds), last_(clock::now()) {}
  /// Fires now.
  bool operator()() const {
    return seconds_ > 0 && std::chrono::duration<double>(clock::now() - last_).count() >= seconds_;
  }
  /// Counts from now on (after its observer ran: the time it took is not counted).
  void restart() { last_ = clock::now(); }

 private:
  double seconds_;  // [s] of wall time
  clock::time_point last_;
};

}  // namespace granwave
