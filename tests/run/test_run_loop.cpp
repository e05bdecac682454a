// The run loop (run/run_loop.h) and its triggers (run/triggers.h): observers see exactly the
// steps their trigger names, in the order they were added; batching the steps between them gives
// the bits of stepping one by one; an observer ends the run; the test interrupt stops it between
// whole steps.
#include "run/run_loop.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "core/errors.h"
#include "tests/sim/sim_test_util.h"

namespace granwave {
namespace {

TEST(Triggers, PeriodicFiresAtMultiplesAndNamesTheNextOne) {
  const Periodic every5(5);
  EXPECT_EQ(every5.next(1), 5);
  EXPECT_EQ(every5.next(5), 5);
  EXPECT_EQ(every5.next(6), 10);
  EXPECT_TRUE(every5(10, 1.0));
  EXPECT_FALSE(every5(11, 1.0));
  const Periodic until(5, 2e-6);  // [s]
  EXPECT_TRUE(until(5, 2e-6));
  EXPECT_FALSE(until(5, 3e-6));
  EXPECT_EQ(until.next(6), 10);  // the time is not known before the steps
}

TEST(Triggers, WallClockOfZeroNeverFires) {
  EXPECT_FALSE(WallClock(0.0)());
}

ResponseEngine forced_engine() {
  const Packing& pk = test::small_packing(200, 2, true);
  EngineOptions o;
  o.friction = true;
  ResponseEngine e(pk.grains, pk.box, test::glass(), o);
  e.set_point_force({test::central_grain(pk), 0.0, -1e-3 * pk.stats.mean_force});
  e.compute_forces();
  return e;
}

// Reference: the same engine stepped one step at a time. The loop takes the steps between the
// observed ones in one call of the engine, which must give the same bits.
TEST(RunLoop, ObserversSeeTheirStepsInOrderAndBatchingKeepsTheBits) {
  ResponseEngine e = forced_engine();
  std::vector<std::string> seen;
  RunLoop loop(e, 100);
  loop.add(Periodic(7), [&](long s) {
    seen.push_back("a" + std::to_string(s));
    return Verdict::go_on;
  });
  loop.add(Periodic(21), [&](long s) {
    seen.push_back("b" + std::to_string(s));
    return Verdict::go_on;
  });
  EXPECT_FALSE(loop.run());
  EXPECT_EQ(e.steps(), 100);
  std::vector<std::string> expected;
  for (long s = 7; s <= 100; s += 7) {
    expected.push_back("a" + std::to_string(s));
    if (s % 21 == 0) expected.push_back("b" + std::to_string(s));
  }
  EXPECT_EQ(seen, expected);
  ResponseEngine one = forced_engine();
  for (int k = 0; k < 100; ++k) one.step();
  EXPECT_EQ(one.ux, e.ux);
  EXPECT_EQ(one.uy, e.uy);
  EXPECT_EQ(one.kinetic_energy(), e.kinetic_energy());
}

TEST(RunLoop, AnObserverThatStopsEndsTheRunAtItsStep) {
  ResponseEngine e = forced_engine();
  int later = 0;
  RunLoop loop(e, 1000);
  loop.add(Periodic(10), [](long s) { return s == 30 ? Verdict::stop : Verdict::go_on; });
  loop.add(Periodic(10), [&](long) {
    ++later;
    return Verdict::go_on;
  });
  EXPECT_TRUE(loop.run());
  EXPECT_EQ(e.steps(), 30);
  EXPECT_EQ(later, 2);  // steps 10 and 20; not 30, where the run ended before it
}

TEST(RunLoop, ContinuesFromTheEnginesStepAndRunsWallClockObserversBetweenSteps) {
  ResponseEngine e = forced_engine();
  e.step(12);
  std::vector<long> at;
  RunLoop loop(e, 40);
  loop.add(WallClock(1e-12), [&] { at.push_back(e.steps()); });  // due before every batch
  loop.add(Periodic(10), [](long) { return Verdict::go_on; });
  loop.run();
  EXPECT_EQ(at, (std::vector<long>{12, 20, 30}));  // between whole steps, before each batch
}

// In a child process: the interrupt flag stays raised for the rest of the process.
TEST(RunLoop, TheTestInterruptStopsBeforeItsStep) {
  EXPECT_EXIT(
      {
        ResponseEngine e = forced_engine();
        RunLoop loop(e, 100, TestInterrupt{17, false});
        try {
          loop.run();
        } catch (const Interrupted&) {
          std::exit(e.steps() == 16 ? 0 : 1);
        }
        std::exit(2);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace granwave
