#include "run/run_loop.h"

#include <algorithm>
#include <csignal>

#include "core/interrupt.h"

namespace granwave {

RunLoop::RunLoop(ResponseEngine& engine, long max_steps, TestInterrupt test)
    : eng_(engine),
      max_steps_(max_steps),
      batch_(static_cast<long>(1e6 / static_cast<double>(engine.reference().size()))),
      test_(test) {}

void RunLoop::add(Periodic when, StepObserver observer) { after_.push_back({when, std::move(observer)}); }

void RunLoop::add(WallClock when, std::function<void()> observer) {
  between_.push_back({when, std::move(observer)});
}

long RunLoop::last_of_batch(long s) const {
  // The steps up to the next sample, snapshot or test interrupt in one call: one team of threads
  // for all of them (the same bits as one by one). At most ~1e6 grain-steps (~0.1 s) a call, so
  // the interrupt flag and the wall clocks are still looked at often.
  long last = std::min(max_steps_, s - 1 + std::max(1L, batch_));
  for (const AfterSteps& a : after_) last = std::min(last, a.when.next(s));
  if (test_.step > s) last = std::min(last, test_.step - 1);
  return last;
}

bool RunLoop::run() {
  for (long s = eng_.steps() + 1; s <= max_steps_; ++s) {
    // Here, between whole steps, the state is what a resume continues from. The flag is one
    // atomic load: polled before every batch of steps, an interrupt is honoured within a batch's
    // wall time.
    if (s == test_.step) test_.kill ? void(std::raise(SIGKILL)) : request_interrupt();
    throw_if_interrupted();
    for (BetweenSteps& b : between_)
      if (b.when()) {
        b.observer();
        b.when.restart();
      }
    const long last = last_of_batch(s);
    eng_.step(last - s + 1);
    s = last;
    for (AfterSteps& a : after_)
      if (a.when(s, eng_.time()) && a.observer(s) == Verdict::stop) return true;
  }
  return false;
}

}  // namespace granwave
