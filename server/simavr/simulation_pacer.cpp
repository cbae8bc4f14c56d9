#include "simulation_pacer.hpp"

#include <algorithm>
#include <iostream>

#include "realtime/realtime_thread.hpp"

namespace hilbench {

namespace {
constexpr std::int64_t kMaxLagNs = 5'000'000;  // real clock: how far the simulation may trail the wall
}

SimulationPacer::SimulationPacer(ClockMode clock, double ts_s, std::size_t group_bytes)
    : clock_(clock), ts_ns_(static_cast<std::int64_t>(ts_s * 1e9)), group_bytes_(std::max<std::size_t>(group_bytes, 1)) {}

void SimulationPacer::start() { epoch_ = monotonic_ns(); }

void SimulationPacer::after_reset() {
  origin_ = -1;
  host_bytes_ = 0;
  next_slot_free_ = 0;
}

void SimulationPacer::firmware_sent(std::int64_t first_ns) {
  if (origin_ < 0) origin_ = first_ns;
}

std::int64_t SimulationPacer::horizon(std::int64_t now, bool free) {
  if (real()) return wall_horizon(now);
  // Before the firmware has said anything since reset: free (the runner's watchdog bounds it).
  if (free || origin_ < 0) return kNever;
  return slot_start(host_bytes_);
}

std::int64_t SimulationPacer::wake_at(std::int64_t now) const { return real() ? epoch_ + now : monotonic_ns() + 50'000'000; }

std::int64_t SimulationPacer::wall_horizon(std::int64_t now) {
  const std::int64_t lag = monotonic_ns() - epoch_ - now;
  max_lag_ns_ = std::max(max_lag_ns_, lag);
  if (lag > kMaxLagNs) {
    epoch_ += lag - kMaxLagNs;
    slipped_ns_ += lag - kMaxLagNs;
    if (slipped_ns_ > 200'000'000 && !lag_warned_) {
      lag_warned_ = true;
      std::cerr << "hilbench firmware: warning: simavr is slower than real time on this machine; the simulation has slipped "
                << slipped_ns_ / 1'000'000 << " ms behind the wall clock so far (its time runs slow)\n";
    }
  }
  return monotonic_ns() - epoch_;
}

std::int64_t SimulationPacer::slot_start(std::uint64_t byte_index) const {
  const auto group = static_cast<std::int64_t>(byte_index / group_bytes_);
  return origin_ + (group + 1) * ts_ns_;
}

std::int64_t SimulationPacer::arrival(std::int64_t now) {
  // Real clock: the simulation never runs ahead of the wall, so "now" is at most one chunk behind when
  // the byte was read; when a loaded machine makes it fall further behind, the byte still goes in at
  // once (a late simulation must not also delay the host's bytes by its lag).
  if (real()) return now;
  if (origin_ < 0) return now;  // still booting: the bytes meet a UART that is not listening yet
  // simavr then spaces a group's bytes at the firmware's baud rate.
  const std::int64_t t = std::max({now, slot_start(host_bytes_), next_slot_free_});
  ++host_bytes_;
  next_slot_free_ = t;
  return t;
}

void SimulationPacer::add_stats(nlohmann::json& j) const {
  j["max_lag_ms"] = static_cast<double>(max_lag_ns_) * 1e-6;
  j["slipped_ms"] = static_cast<double>(slipped_ns_) * 1e-6;
}

}  // namespace hilbench
