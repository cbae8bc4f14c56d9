#pragma once
// `--pacing batched`: one release thread for many devices (a lab's seats). Each device gets a queue
// (make_queue); the thread sleeps, without spinning, until the earliest byte due in any queue, but never
// wakes sooner than `min_gap` after its previous wake-up, and then writes every byte due in every queue,
// one write per device. So the wake-ups per second are bounded by 1 / min_gap whatever the number of
// devices, no byte leaves before its modelled instant, and a byte is late by at most min_gap plus the
// OS's wake-up latency. (Precise pacing, a thread per device spinning before each deadline, is
// TxScheduler.)
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "byte_releaser.hpp"

namespace hilbench {

class ReleaseService {
 public:
  static constexpr std::int64_t kDefaultMinGapNs = 250'000;

  explicit ReleaseService(std::int64_t min_gap_ns = kDefaultMinGapNs);
  ~ReleaseService();
  ReleaseService(const ReleaseService&) = delete;
  ReleaseService& operator=(const ReleaseService&) = delete;

  // One device's queue; its times are bench times from `epoch_ns` (CLOCK_MONOTONIC). The queue must be
  // destroyed before the service.
  [[nodiscard]] std::unique_ptr<ByteReleaser> make_queue(std::int64_t epoch_ns, ByteReleaser::WriteFn write,
                                                         ByteReleaser::CompletedFn completed);
  // Starts the thread once (the first queue's start); stops it when the service ends.
  void start(bool realtime_priority);
  [[nodiscard]] bool realtime_granted() const { return fifo_; }
  [[nodiscard]] std::uint64_t wakeups() const;

  class Queue;

 private:
  void run();
  void add(Queue* q);
  void remove(Queue* q);
  // Under `lock`: waits until the thread is not writing q's batch (a round takes them unlocked).
  void wait_round_done(std::unique_lock<std::mutex>& lock, const Queue* q);

  std::int64_t min_gap_ns_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;      // the thread: a byte due sooner, a queue added, stop
  std::condition_variable released_;  // remove(), drop_after(): the round that was writing its queue has ended
  std::vector<Queue*> queues_;
  std::int64_t planned_wake_ = 0;    // absolute CLOCK_MONOTONIC ns the thread sleeps until (0: idle)
  std::int64_t earliest_wake_ = 0;   // the previous wake-up + min_gap: no wake-up before it
  std::uint64_t wakeups_ = 0;
  bool releasing_ = false;               // the thread is writing releasing_queues_' batches, unlocked
  std::vector<Queue*> releasing_queues_;
  bool stopping_ = false;
  bool started_ = false;
  bool fifo_ = false;
  std::thread thread_;
};

}  // namespace hilbench
