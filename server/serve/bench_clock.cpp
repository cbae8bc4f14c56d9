#include "bench_clock.hpp"

#include <limits>

#include "realtime/realtime_thread.hpp"
#include "realtime/release_service.hpp"
#include "realtime/tx_scheduler.hpp"

namespace hilbench {

namespace {

// The MCU engine runs loop iterations up to this far ahead of the wall clock, so that a reply's bytes
// are scheduled well before their release (the first leaves >= 0.7 ms after a command completes).
constexpr std::int64_t kLookaheadNs = 1'000'000;
// Host bytes the modelled RX wire may be behind by before the transport reads no more (about what a
// USB-serial bridge buffers; a host's 4-byte command never comes near it). The engine computes what
// each received byte causes when it lands, so without a bound a host writing a megabyte at once would
// have the device computed 40 s ahead (at 250000 baud), its replies held in memory, and the next
// host's commands queued behind it.
constexpr std::int64_t kMaxRxBacklogBytes = 256;

class RealClock final : public BenchClock {
 public:
  RealClock(std::int64_t epoch_mono_ns, Pacing pacing, std::shared_ptr<ReleaseService> shared)
      : BenchClock(epoch_mono_ns), pacing_(pacing), service_(std::move(shared)) {}
  ~RealClock() override { RealClock::stop(); }

  [[nodiscard]] bool lockstep() const override { return false; }
  [[nodiscard]] RecordTimebase record_timebase() const override { return {epoch_ns_, epoch_ns_}; }

  void start(ClockSinks sinks, bool realtime_priority) override {
    // Only the release thread gets a real-time priority. The I/O thread stays a normal thread on
    // purpose: the kernel work that moves bytes through the pty runs as a normal-priority kworker, and a
    // real-time I/O thread (writing record rows, integrating the plant) would delay it (measured: the
    // host saw replies ~70 µs later).
    if (realtime_priority) lock_process_memory();
    ByteReleaser::CompletedFn completed = [post = sinks.post, done = sinks.packet_done](const std::shared_ptr<PacketRecord>& r, std::int64_t at,
                                                                                       bool delivered) {
      // The release thread only hands the row over: file I/O there would delay the next byte and keep
      // the kernel's pty delivery work (queued on this CPU) from running.
      post([done, r, at, delivered] { done(r, at, delivered); });
    };
    if (pacing_ == Pacing::batched) {
      if (!service_) service_ = std::make_shared<ReleaseService>();  // serve --pacing batched: a service of its own
      scheduler_ = service_->make_queue(epoch_ns_, sinks.write, std::move(completed));
    } else {
      scheduler_ = std::make_unique<TxScheduler>(epoch_ns_, sinks.write, std::move(completed));
    }
    scheduler_->start(realtime_priority);
  }
  void stop() override {
    if (scheduler_) scheduler_->stop();
  }

  [[nodiscard]] BenchNs event_time(const McuEngine&, std::int64_t mono) const override { return mono - epoch_ns_; }
  [[nodiscard]] BenchNs present(const McuEngine&) const override { return now_ns(); }
  [[nodiscard]] BenchNs power_on_time() const override { return now_ns(); }

  void receive(McuEngine& engine, std::span<const std::uint8_t> bytes, std::int64_t mono, std::int64_t delivery_latency_ns) override {
    engine.receive(bytes, mono - epoch_ns_ - delivery_latency_ns, mono - epoch_ns_);
  }

  [[nodiscard]] std::optional<std::int64_t> hold_host_until(const McuEngine& engine) const override {
    // Read on once the wire has carried what it has (the read after takes at most one buffer).
    const BenchNs free_at = engine.rx_wire_free_at();
    if (free_at - now_ns() <= kMaxRxBacklogBytes * engine.byte_time()) return std::nullopt;
    return epoch_ns_ + free_at;
  }

  std::optional<BenchNs> pump(McuEngine& engine, const WireOut& wire) override {
    engine.run_until(now_ns() + kLookaheadNs);
    auto bytes = engine.take_scheduled();
    wire(bytes);
    scheduler_->push(std::move(bytes));
    const auto next = engine.next_event_time();
    if (!next) return std::nullopt;
    return *next - kLookaheadNs;
  }

  void drop_after(BenchNs t) override {
    if (scheduler_) scheduler_->drop_after(t);
  }
  [[nodiscard]] std::uint64_t bytes_refused() const override { return scheduler_ ? scheduler_->bytes_refused() : 0; }
  void add_stats(nlohmann::json& j) const override {
    if (!scheduler_) return;
    const Quantiles l = scheduler_->lateness_us();
    j["last_byte_lateness_us"] = {{"count", l.count}, {"p50", l.p50}, {"p99", l.p99}, {"p999", l.p999}, {"max", l.max}};
    j["realtime_priority"] = scheduler_->realtime_granted();
    j["pacing"] = pacing_name(pacing_);
  }
  [[nodiscard]] bool plant_follows_wall() const override { return true; }
  void reset_timing() override {
    if (scheduler_) scheduler_->reset_lateness();
  }

 private:
  Pacing pacing_;
  std::shared_ptr<ReleaseService> service_;  // batched pacing; outlives scheduler_ (declared first)
  std::unique_ptr<ByteReleaser> scheduler_;
};

class LockstepClock final : public BenchClock {
 public:
  using BenchClock::BenchClock;

  [[nodiscard]] bool lockstep() const override { return true; }
  // Model columns in simulated seconds; wall columns on the wall.
  [[nodiscard]] RecordTimebase record_timebase() const override { return {epoch_ns_, 0}; }

  void start(ClockSinks sinks, bool) override { sinks_ = std::move(sinks); }
  void stop() override {}

  [[nodiscard]] BenchNs event_time(const McuEngine& engine, std::int64_t) const override { return engine.lockstep_time(); }
  [[nodiscard]] BenchNs present(const McuEngine& engine) const override { return engine.lockstep_time(); }
  [[nodiscard]] BenchNs power_on_time() const override { return 0; }

  void receive(McuEngine& engine, std::span<const std::uint8_t> bytes, std::int64_t mono, std::int64_t) override {
    engine.receive_lockstep(bytes, mono - epoch_ns_);
  }

  std::optional<BenchNs> pump(McuEngine& engine, const WireOut& wire) override {
    // No waiting: everything the bytes caused happens now, and its output is written at once.
    engine.run_until(std::numeric_limits<std::int64_t>::max());
    auto bytes = engine.take_scheduled();
    if (bytes.empty()) return std::nullopt;
    wire(bytes);
    std::vector<std::uint8_t> out;
    out.reserve(bytes.size());
    for (const auto& b : bytes) {
      if (!b.lost) out.push_back(b.value);
    }
    const std::size_t accepted = sinks_.write(out);
    refused_ += out.size() - accepted;
    const std::int64_t at = now_ns();
    for (const auto& b : bytes) {
      if (b.completes) sinks_.packet_done(b.completes, at, accepted == out.size());
    }
    return std::nullopt;
  }

  // The host's bytes are taken as commands k·ts apart, whenever they come: nothing to wait for.
  [[nodiscard]] std::optional<std::int64_t> hold_host_until(const McuEngine&) const override { return std::nullopt; }
  void drop_after(BenchNs) override {}  // nothing waits for the wire
  [[nodiscard]] std::uint64_t bytes_refused() const override { return refused_; }
  void add_stats(nlohmann::json&) const override {}
  [[nodiscard]] bool plant_follows_wall() const override { return false; }

 private:
  ClockSinks sinks_;
  std::uint64_t refused_ = 0;
};

}  // namespace

std::int64_t BenchClock::now_ns() const { return monotonic_ns() - epoch_ns_; }

std::unique_ptr<BenchClock> make_bench_clock(ClockMode mode, std::int64_t epoch_mono_ns, Pacing pacing,
                                             std::shared_ptr<ReleaseService> shared_release) {
  if (mode == ClockMode::lockstep) return std::make_unique<LockstepClock>(epoch_mono_ns);
  return std::make_unique<RealClock>(epoch_mono_ns, pacing, std::move(shared_release));
}

}  // namespace hilbench
