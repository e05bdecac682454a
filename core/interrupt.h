#pragma once
/// Cooperative interruption: SIGINT or SIGTERM (what `timeout` and batch schedulers send) sets a
/// flag that long loops poll, so files close cleanly.

namespace granwave {

/// Installs the SIGINT and SIGTERM handlers (once, from main).
void install_interrupt_handler();
/// True once SIGINT or SIGTERM was received (or request_interrupt() called).
bool interrupt_requested();
/// Throws granwave::Interrupted if an interrupt was requested. One relaxed atomic load: cheap
/// enough to call every step.
void throw_if_interrupted();
/// Raises the flag as the signal handler does (tests: an interrupt at a chosen step).
void request_interrupt();
/// Tests only: when GRANWAVE_TEST_SLOW_LOOP names `loop` ("neighbor_list", "reference_stress"),
/// the milliseconds each of its iterations should sleep (100), after announcing on stderr that the
/// loop is being slowed; 0 otherwise. A test makes a setup loop long on any machine with it, to
/// check that the loop polls the flag. Call once, outside the loop.
int test_slow_loop_ms(const char* loop);
/// Sleeps `ms` milliseconds (test_slow_loop_ms's delay; nothing for 0).
void test_sleep_ms(int ms);

}  // namespace granwave
