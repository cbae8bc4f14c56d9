#include "release_service.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <limits>

#include "core/config_error.hpp"
#include "lateness_window.hpp"
#include "mcu/packet_record.hpp"
#include "realtime_thread.hpp"

namespace hilbench {

const char* pacing_name(Pacing pacing) { return pacing == Pacing::precise ? "precise" : "batched"; }

Pacing parse_pacing(const std::string& text, const std::string& where) {
  if (text == "precise") return Pacing::precise;
  if (text == "batched") return Pacing::batched;
  throw ConfigError(where + ": expected precise or batched, got '" + text + "'");
}

// One device's bytes, in release order. Guarded by the service's mutex.
class ReleaseService::Queue final : public ByteReleaser {
 public:
  Queue(ReleaseService& service, std::int64_t epoch_ns, WriteFn write, CompletedFn completed)
      : service_(service), epoch_ns_(epoch_ns), write_(std::move(write)), completed_(std::move(completed)) {}
  ~Queue() override { Queue::stop(); }

  void start(bool realtime_priority) override {
    service_.add(this);
    service_.start(realtime_priority);
  }
  void stop() override { service_.remove(this); }

  void push(std::vector<ScheduledByte> bytes) override {
    if (bytes.empty()) return;
    bool earlier = false;
    {
      std::lock_guard lock(service_.mutex_);
      const std::int64_t first = std::max(epoch_ns_ + bytes.front().release, service_.earliest_wake_);
      for (auto& b : bytes) queue_.push_back(std::move(b));
      // Wake the thread only when it would sleep past this byte (or is idle): most pushes are not.
      earlier = service_.planned_wake_ == 0 || first < service_.planned_wake_;
    }
    if (earlier) service_.wake_.notify_one();
  }

  std::size_t drop_after(std::int64_t t_ns) override {
    std::vector<std::shared_ptr<PacketRecord>> lost;
    std::size_t n = 0;
    {
      std::unique_lock lock(service_.mutex_);
      service_.wait_round_done(lock, this);
      n = erase_after(queue_, t_ns, lost);
    }
    for (const auto& record : lost) completed_(record, monotonic_ns() - epoch_ns_, false);
    return n;
  }

  [[nodiscard]] std::uint64_t bytes_refused() const override { return refused_.load(); }
  [[nodiscard]] Quantiles lateness_us() const override {
    std::vector<double> window;
    {
      std::lock_guard lock(service_.mutex_);
      window = lateness_.copy();
    }
    return summarize(std::move(window));
  }
  [[nodiscard]] bool realtime_granted() const override { return service_.realtime_granted(); }
  void reset_lateness() override {
    std::lock_guard lock(service_.mutex_);
    lateness_.clear();
  }

  // The service's thread, under its lock: the earliest release, absolute (max when empty).
  [[nodiscard]] std::int64_t next_due() const {
    return queue_.empty() ? std::numeric_limits<std::int64_t>::max() : epoch_ns_ + queue_.front().release;
  }
  // Under the lock: takes every byte due by `now` (absolute) into the batch.
  void take_due(std::int64_t now) {
    batch_.clear();
    finished_.clear();
    const std::int64_t bench_now = now - epoch_ns_;
    while (!queue_.empty() && queue_.front().release <= bench_now) {
      if (!queue_.front().lost) batch_.push_back(queue_.front().value);
      if (queue_.front().completes) finished_.emplace_back(std::move(queue_.front().completes), queue_.front().release);
      queue_.pop_front();
    }
  }
  [[nodiscard]] bool has_batch() const { return !batch_.empty() || !finished_.empty(); }
  // Outside the lock: the write and the completions; returns the lateness samples to add under it.
  void release_batch() {
    std::size_t accepted = 0;
    if (!batch_.empty()) accepted = write_(batch_);
    const std::int64_t written_at = monotonic_ns() - epoch_ns_;
    refused_ += batch_.size() - accepted;
    lateness_batch_.clear();
    for (const auto& [record, release] : finished_) {
      completed_(record, written_at, accepted == batch_.size());
      lateness_batch_.push_back(static_cast<double>(written_at - release) * 1e-3);
    }
  }
  void record_lateness() {
    for (const double l : lateness_batch_) lateness_.add(l);
  }

 private:
  ReleaseService& service_;
  std::int64_t epoch_ns_;
  WriteFn write_;
  CompletedFn completed_;
  std::deque<ScheduledByte> queue_;
  LatenessWindow lateness_{1 << 12};  // per seat: a lab has hundreds
  std::atomic<std::uint64_t> refused_{0};
  // The thread's scratch, reused between wake-ups.
  std::vector<std::uint8_t> batch_;
  std::vector<std::pair<std::shared_ptr<PacketRecord>, std::int64_t>> finished_;
  std::vector<double> lateness_batch_;
};

ReleaseService::ReleaseService(std::int64_t min_gap_ns) : min_gap_ns_(min_gap_ns) {}

ReleaseService::~ReleaseService() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::unique_ptr<ByteReleaser> ReleaseService::make_queue(std::int64_t epoch_ns, ByteReleaser::WriteFn write,
                                                         ByteReleaser::CompletedFn completed) {
  return std::make_unique<Queue>(*this, epoch_ns, std::move(write), std::move(completed));
}

void ReleaseService::start(bool realtime_priority) {
  std::lock_guard lock(mutex_);
  if (started_) return;
  started_ = true;
  thread_ = std::thread([this, realtime_priority] {
    if (realtime_priority) {
      const bool fifo = make_current_thread_realtime(20).fifo;
      std::lock_guard inner(mutex_);
      fifo_ = fifo;
    }
    run();
  });
}

std::uint64_t ReleaseService::wakeups() const {
  std::lock_guard lock(mutex_);
  return wakeups_;
}

void ReleaseService::add(Queue* q) {
  {
    std::lock_guard lock(mutex_);
    if (std::find(queues_.begin(), queues_.end(), q) == queues_.end()) queues_.push_back(q);
  }
  wake_.notify_one();
}

void ReleaseService::wait_round_done(std::unique_lock<std::mutex>& lock, const Queue* q) {
  released_.wait(lock, [&] { return !releasing_ || std::find(releasing_queues_.begin(), releasing_queues_.end(), q) == releasing_queues_.end(); });
}

void ReleaseService::remove(Queue* q) {
  // The thread writes a round's batches with the lock released: a queue in that round is removed (and
  // then destroyed) only once the round has ended.
  std::unique_lock lock(mutex_);
  wait_round_done(lock, q);
  std::erase(queues_, q);
}

void ReleaseService::run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    std::int64_t due = std::numeric_limits<std::int64_t>::max();
    for (const Queue* q : queues_) due = std::min(due, q->next_due());
    if (due == std::numeric_limits<std::int64_t>::max()) {
      planned_wake_ = 0;
      wake_.wait(lock);
      continue;
    }
    // Batching: no sooner than min_gap after the previous wake-up; bytes due meanwhile wait for it.
    const std::int64_t wake_at = std::max(due, earliest_wake_);
    if (monotonic_ns() < wake_at) {
      planned_wake_ = wake_at;
      wake_.wait_until(lock, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(wake_at)));
      continue;  // woken early (a push of an earlier byte, a stop) or on time: recompute
    }
    planned_wake_ = std::numeric_limits<std::int64_t>::max();  // busy: pushes need not notify
    const std::int64_t now = monotonic_ns();
    earliest_wake_ = now + min_gap_ns_;
    ++wakeups_;
    releasing_queues_.clear();
    for (Queue* q : queues_) {
      q->take_due(now);
      if (q->has_batch()) releasing_queues_.push_back(q);
    }
    releasing_ = true;
    lock.unlock();
    for (Queue* q : releasing_queues_) q->release_batch();
    lock.lock();
    for (Queue* q : releasing_queues_) q->record_lateness();
    releasing_ = false;
    releasing_queues_.clear();
    released_.notify_all();  // a remove() waiting for this round
  }
}

}  // namespace hilbench
