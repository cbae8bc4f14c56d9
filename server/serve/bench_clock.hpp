#pragma once
// When things happen on the bench, the one place that differs between the two clocks:
//   real      bench time is CLOCK_MONOTONIC since the session started; the engine runs a little ahead
//             of the wall and a real-time thread releases each byte at its modelled instant;
//   lockstep  bench time is simulated; host bytes arrive k·ts after the boot packet, and whatever they
//             cause is computed and written at once.
// The serve session asks the clock instead of testing the mode.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bench_time.hpp"
#include "device/device.hpp"
#include "mcu/mcu_engine.hpp"
#include "realtime/byte_releaser.hpp"

namespace hilbench {

// Where the clock hands bytes and finished packets.
struct ClockSinks {
  std::function<std::size_t(std::span<const std::uint8_t>)> write;  // the transport; returns how many it took
  // A packet's last byte left (or was refused) at bench time `at`; called on the I/O thread.
  std::function<void(const std::shared_ptr<PacketRecord>&, std::int64_t at, bool delivered)> packet_done;
  // Hands a call to the I/O thread (the release thread never writes records itself).
  std::function<void(std::function<void()>)> post;
};

// What the wire does to the MCU's bytes before they leave (faults, a host at the wrong speed).
using WireOut = std::function<void(std::vector<ScheduledByte>&)>;

class BenchClock {
 public:
  explicit BenchClock(std::int64_t epoch_mono_ns) : epoch_ns_(epoch_mono_ns) {}
  virtual ~BenchClock() = default;

  [[nodiscard]] virtual bool lockstep() const = 0;
  [[nodiscard]] std::int64_t epoch_ns() const { return epoch_ns_; }
  [[nodiscard]] std::int64_t now_ns() const;  // wall time since the epoch (statistics, pacing)
  [[nodiscard]] virtual RecordTimebase record_timebase() const = 0;

  virtual void start(ClockSinks sinks, bool realtime_priority) = 0;
  virtual void stop() = 0;
  // The bench time of a host event seen at CLOCK_MONOTONIC `mono` (an open, a close).
  [[nodiscard]] virtual BenchNs event_time(const McuEngine& engine, std::int64_t mono) const = 0;
  // The present for an edit from outside (a control request): the wall, or the engine's simulated now.
  [[nodiscard]] virtual BenchNs present(const McuEngine& engine) const = 0;
  // When the MCU powers on (the board is powered before any host opens it).
  [[nodiscard]] virtual BenchNs power_on_time() const = 0;
  // Host bytes read at `mono`; the host wrote them about `delivery_latency_ns` earlier.
  virtual void receive(McuEngine& engine, std::span<const std::uint8_t> bytes, std::int64_t mono, std::int64_t delivery_latency_ns) = 0;
  // After host bytes were received: until when (CLOCK_MONOTONIC) the transport should read no more,
  // because the modelled wire is that far behind the host; nullopt: read on.
  [[nodiscard]] virtual std::optional<std::int64_t> hold_host_until(const McuEngine& engine) const = 0;
  // Runs the engine as far as it may run now and hands its bytes on through `wire`. Returns when to
  // pump again (bench time), if the engine has more to do later.
  virtual std::optional<BenchNs> pump(McuEngine& engine, const WireOut& wire) = 0;
  // A reset at t: bytes not yet on the wire by then are lost.
  virtual void drop_after(BenchNs t) = 0;
  [[nodiscard]] virtual std::uint64_t bytes_refused() const = 0;
  virtual void add_stats(nlohmann::json& stats) const = 0;
  // The timing statistics start again from now (real clock; nothing in lockstep).
  virtual void reset_timing() {}
  // Whether the plant may be advanced to the wall for a look (the dashboard) between host events.
  [[nodiscard]] virtual bool plant_follows_wall() const = 0;

 protected:
  std::int64_t epoch_ns_;
};

class ReleaseService;
// Real clock: `pacing` picks the byte releaser; batched pacing uses `shared_release` (a lab's one
// thread for all seats) or, without it, a service of its own.
[[nodiscard]] std::unique_ptr<BenchClock> make_bench_clock(ClockMode mode, std::int64_t epoch_mono_ns, Pacing pacing = Pacing::precise,
                                                           std::shared_ptr<ReleaseService> shared_release = nullptr);

}  // namespace hilbench
