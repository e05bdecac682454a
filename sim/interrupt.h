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

}  // namespace granwave
