#include "realtime_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace hilbench {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

RealtimeSetup make_current_thread_realtime(int priority) {
  RealtimeSetup result;
  // Timer slack (default 50 µs) would delay every wake-up; ask for the minimum.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  result.fifo = rc == 0;
  if (rc != 0) result.note = std::string("SCHED_FIFO not granted: ") + std::strerror(rc);
  return result;
}

bool lock_process_memory() {
#if defined(HILBENCH_ASAN)
  return false;
#else
  return mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
#endif
}

void sleep_until_ns(std::int64_t deadline_ns, std::int64_t spin_ns) {
  const std::int64_t wake = deadline_ns - spin_ns;
  if (monotonic_ns() < wake) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(wake / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(wake % 1'000'000'000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
  while (monotonic_ns() < deadline_ns) {
    // spin: the last few tens of microseconds are not worth a context switch
  }
}

}  // namespace hilbench
