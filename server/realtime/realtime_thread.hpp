#pragma once
// Helpers for the one thread whose timing matters: real-time priority when the system allows it, locked
// memory, and sleeping until an absolute CLOCK_MONOTONIC deadline with a short final spin.
#include <cstdint>
#include <string>

namespace hilbench {

[[nodiscard]] std::int64_t monotonic_ns();

struct RealtimeSetup {
  bool fifo = false;         // SCHED_FIFO granted
  bool memory_locked = false;
  std::string note;          // why not, for --verbose diagnostics
};

// Call on the real-time thread itself. Falls back quietly (the result says what was granted).
RealtimeSetup make_current_thread_realtime(int priority);
// mlockall(MCL_CURRENT | MCL_FUTURE) unless running under a sanitizer (its shadow memory is huge).
bool lock_process_memory();

// Sleeps until `deadline_ns` on CLOCK_MONOTONIC: clock_nanosleep(TIMER_ABSTIME) to `spin_ns` before it,
// then spins, because the kernel's wake-up latency is tens of microseconds and varies.
void sleep_until_ns(std::int64_t deadline_ns, std::int64_t spin_ns);

}  // namespace hilbench
