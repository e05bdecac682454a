#include "core/interrupt.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "core/errors.h"

namespace granwave {
namespace {
// Lock-free, so it is safe to set from a signal handler.
std::atomic<int> g_interrupted{0};
static_assert(std::atomic<int>::is_always_lock_free);
extern "C" void on_signal(int) { g_interrupted.store(1, std::memory_order_relaxed); }
}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a write interrupted by the signal resumes; the loops see the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool interrupt_requested() { return g_interrupted.load(std::memory_order_relaxed) != 0; }
void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted();
}
void request_interrupt() { g_interrupted.store(1, std::memory_order_relaxed); }
int test_slow_loop_ms(const char* loop) {
  const char* env = std::getenv("GRANWAVE_TEST_SLOW_LOOP");
  if (!env || std::strcmp(env, loop) != 0) return 0;
  std::fprintf(stderr, "granwave: test: GRANWAVE_TEST_SLOW_LOOP: slowing %s\n", loop);
  std::fflush(stderr);
  return 100;
}
void test_sleep_ms(int ms) {
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

}  // namespace granwave
