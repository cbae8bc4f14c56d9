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

#include "mcu/uart_lines.hpp"
#include "util/quantiles.hpp"

namespace hilbench {

class TxScheduler {
 public:
  // write: hands bytes to the transport now, returns how many it accepted.
  // completed: a packet's last byte was handed over at `actual_ns` (bench time) — or dropped.
  using WriteFn = std::function<std::size_t(std::span<const std::uint8_t>)>;
  using CompletedFn = std::function<void(const std::shared_ptr<PacketRecord>&, std::int64_t actual_ns, bool delivered)>;

  TxScheduler(std::int64_t epoch_ns, WriteFn write, CompletedFn completed);
  ~TxScheduler();
  TxScheduler(const TxScheduler&) = delete;
  TxScheduler& operator=(const TxScheduler&) = delete;

  void start(bool realtime_priority);
  void stop();
  void push(std::vector<ScheduledByte> bytes);
  // Drops every byte not released by bench time t (a reset); returns how many.
  std::size_t drop_after(std::int64_t t_ns);

  [[nodiscard]] std::uint64_t bytes_written() const { return written_.load(); }
  [[nodiscard]] std::uint64_t bytes_refused() const { return refused_.load(); }
  [[nodiscard]] Quantiles lateness_us() const;  // last byte of each packet: written − modelled
  [[nodiscard]] bool realtime_granted() const { return fifo_.load(); }

 private:
  void run();

  std::int64_t epoch_ns_;
  WriteFn write_;
  CompletedFn completed_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<ScheduledByte> queue_;
  std::vector<double> lateness_us_;  // bounded ring of the most recent packets
  std::size_t lateness_next_ = 0;
  bool stopping_ = false;
  bool realtime_ = false;
  std::thread thread_;
  std::atomic<std::uint64_t> written_{0}, refused_{0};
  std::atomic<bool> fifo_{false};
};

}  // namespace hilbench
