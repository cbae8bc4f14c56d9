#pragma once
// What the transport's (io_context) thread hands to the simulation thread of `hilbench firmware`: the
// host opened or closed the port, or wrote bytes, each stamped with the monotonic clock.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "realtime/realtime_thread.hpp"

namespace hilbench {

struct HostEvent {
  enum class Kind { opened, closed, bytes } kind = Kind::bytes;
  std::int64_t mono_ns = 0;
  std::vector<std::uint8_t> bytes;
};

class HostEvents {
 public:
  void push(HostEvent e) {
    {
      std::lock_guard lock(mutex_);
      events_.push_back(std::move(e));
    }
    cv_.notify_one();
  }
  void wake() { cv_.notify_one(); }
  // Returns at once if events are waiting, else waits until one arrives, `stop`, or `deadline_mono_ns`
  // (at most 50 ms, so a stop request is seen).
  std::deque<HostEvent> take(std::int64_t deadline_mono_ns, const std::atomic<bool>& stop) {
    std::unique_lock lock(mutex_);
    if (events_.empty() && deadline_mono_ns > monotonic_ns()) {
      const auto wait = std::chrono::nanoseconds(std::min<std::int64_t>(deadline_mono_ns - monotonic_ns(), 50'000'000));
      cv_.wait_for(lock, wait, [&] { return !events_.empty() || stop.load(); });
    }
    std::deque<HostEvent> out;
    out.swap(events_);
    return out;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<HostEvent> events_;
};

}  // namespace hilbench
