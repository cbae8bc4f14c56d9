#include "tx_scheduler.hpp"

#include <algorithm>

#include "mcu/packet_record.hpp"
#include "realtime_thread.hpp"

namespace hilbench {

namespace {
// The final stretch before a deadline is spun, not slept: a clock_nanosleep wake-up in a VM often takes
// tens of microseconds. The last byte of a packet, whose readable time the host measures, gets a longer
// spin (it covers the whole byte gap at 115200 baud); the others only need to be no earlier than due.
constexpr std::int64_t kSpinNs = 60'000;
constexpr std::int64_t kLastByteSpinNs = 250'000;
}  // namespace

TxScheduler::TxScheduler(std::int64_t epoch_ns, WriteFn write, CompletedFn completed)
    : epoch_ns_(epoch_ns), write_(std::move(write)), completed_(std::move(completed)) {}

TxScheduler::~TxScheduler() { stop(); }

void TxScheduler::start(bool realtime_priority) {
  realtime_ = realtime_priority;
  thread_ = std::thread([this] { run(); });
}

void TxScheduler::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TxScheduler::push(std::vector<ScheduledByte> bytes) {
  if (bytes.empty()) return;
  {
    std::lock_guard lock(mutex_);
    for (auto& b : bytes) queue_.push_back(std::move(b));
  }
  wake_.notify_one();
}

std::size_t TxScheduler::drop_after(std::int64_t t_ns) {
  std::vector<std::shared_ptr<PacketRecord>> lost;
  std::size_t n = 0;
  {
    std::unique_lock lock(mutex_);
    written_batch_.wait(lock, [&] { return !writing_; });
    n = erase_after(queue_, t_ns, lost);
  }
  for (const auto& record : lost) completed_(record, monotonic_ns() - epoch_ns_, false);
  return n;
}

void TxScheduler::run() {
  if (realtime_) fifo_ = make_current_thread_realtime(20).fifo;
  std::vector<std::uint8_t> batch;
  std::vector<std::pair<std::shared_ptr<PacketRecord>, std::int64_t>> finished;
  batch.reserve(256);
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    const std::int64_t deadline = queue_.front().release;
    const bool completes_packet = queue_.front().completes != nullptr;
    lock.unlock();
    sleep_until_ns(epoch_ns_ + deadline, completes_packet ? kLastByteSpinNs : kSpinNs);
    lock.lock();
    // Everything due now goes out in one write; bytes queued later than the deadline stay.
    const std::int64_t now = monotonic_ns() - epoch_ns_;
    batch.clear();
    finished.clear();
    while (!queue_.empty() && queue_.front().release <= now) {
      if (!queue_.front().lost) batch.push_back(queue_.front().value);
      if (queue_.front().completes) finished.emplace_back(std::move(queue_.front().completes), queue_.front().release);
      queue_.pop_front();
    }
    writing_ = true;
    lock.unlock();
    std::size_t accepted = 0;
    if (!batch.empty()) accepted = write_(batch);
    const std::int64_t written_at = monotonic_ns() - epoch_ns_;
    written_ += accepted;
    refused_ += batch.size() - accepted;
    for (const auto& [record, release] : finished) {
      completed_(record, written_at, accepted == batch.size());
    }
    lock.lock();
    writing_ = false;
    written_batch_.notify_all();
    for (const auto& [record, release] : finished) {
      lateness_.add(static_cast<double>(written_at - release) * 1e-3);
    }
  }
}

Quantiles TxScheduler::lateness_us() const {
  // Copy under the lock, sort outside it: the release thread takes this lock before every byte, and
  // sorting the 131072-sample window would stall it for milliseconds on each control `state` request.
  std::vector<double> window;
  {
    std::lock_guard lock(mutex_);
    window = lateness_.copy();
  }
  return summarize(std::move(window));
}

}  // namespace hilbench
