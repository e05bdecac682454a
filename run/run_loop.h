#pragma once
/// The run loop (HOOMD's Simulation::run with its Analyzers and Updaters): it owns the steps of a
/// response engine and calls, in the order they were added, the observers whose trigger fires:
/// analyzers that look (the recorder's samples and snapshots, the stability and equilibrium
/// checks, a checkpoint) and updaters that change what the engine integrates (the hybrid and
/// linear switches). Any observer may end the run.
#include <functional>
#include <vector>

#include "run/triggers.h"
#include "sim/response.h"

namespace granwave {

/// What an observer tells the loop.
enum class Verdict { go_on, stop };

/// Tests only: an interrupt raised before step `step` as SIGINT would, or with `kill` a SIGKILL
/// there (deterministic interrupts for the resume tests); none when `step` < 0.
struct TestInterrupt {
  long step = -1;
  bool kill = false;
};

class RunLoop {
 public:
  /// Runs after the step it is given, when its trigger fires.
  using StepObserver = std::function<Verdict(long step)>;
  /// Steps `engine` from its current step on, up to step `max_steps`.
  RunLoop(ResponseEngine& engine, long max_steps, TestInterrupt test = {});
  /// `observer` runs after every step at which `when` fires.
  void add(Periodic when, StepObserver observer);
  /// `observer` runs between whole steps when `when` fires, before the engine's next steps.
  void add(WallClock when, std::function<void()> observer);
  /// Steps until an observer stops the run (true) or step `max_steps` is taken (false). Throws
  /// Interrupted (core/interrupt.h) between whole steps, and whatever an observer throws.
  bool run();

 private:
  /// The last step of the batch from step `s`: up to the next step any observer looks at.
  long last_of_batch(long s) const;

  struct AfterSteps {
    Periodic when;
    StepObserver observer;
  };
  struct BetweenSteps {
    WallClock when;
    std::function<void()> observer;
  };
  ResponseEngine& eng_;
  long max_steps_;
  long batch_;  // steps a call of the engine, at most
  TestInterrupt test_;
  std::vector<AfterSteps> after_;
  std::vector<BetweenSteps> between_;
};

}  // namespace granwave
