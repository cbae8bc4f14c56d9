#pragma once
// Releases the MCU's reply bytes to the host at their modelled instants, from a dedicated real-time
// thread. A byte is never written before its release time; the last byte of a packet is written as
// close to it as the OS allows (absolute-deadline sleep plus a short spin). Writes are non-blocking: a
// host that does not read makes the transport refuse bytes, which are dropped and counted, so the loop
// never blocks and memory never grows (the MCU model itself bounds what is queued here).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "byte_releaser.hpp"
#include "lateness_window.hpp"

namespace hilbench {

class TxScheduler final : public ByteReleaser {
 public:
  TxScheduler(std::int64_t epoch_ns, WriteFn write, CompletedFn completed);
  ~TxScheduler() override;
  TxScheduler(const TxScheduler&) = delete;
  TxScheduler& operator=(const TxScheduler&) = delete;

  void start(bool realtime_priority) override;
  void stop() override;
  void push(std::vector<ScheduledByte> bytes) override;
  std::size_t drop_after(std::int64_t t_ns) override;

  [[nodiscard]] std::uint64_t bytes_written() const { return written_.load(); }
  [[nodiscard]] std::uint64_t bytes_refused() const override { return refused_.load(); }
  [[nodiscard]] Quantiles lateness_us() const override;
  [[nodiscard]] bool realtime_granted() const override { return fifo_.load(); }
  void reset_lateness() override {
    std::lock_guard lock(mutex_);
    lateness_.clear();
  }

 private:
  void run();

  std::int64_t epoch_ns_;
  WriteFn write_;
  CompletedFn completed_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable written_batch_;  // drop_after(): the batch being written is done
  bool writing_ = false;                   // the thread is writing a batch it took, unlocked
  std::deque<ScheduledByte> queue_;
  LatenessWindow lateness_{1 << 17};
  bool stopping_ = false;
  bool realtime_ = false;
  std::thread thread_;
  std::atomic<std::uint64_t> written_{0}, refused_{0};
  std::atomic<bool> fifo_{false};
};

}  // namespace hilbench
