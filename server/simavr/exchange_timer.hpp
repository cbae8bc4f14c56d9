#pragma once
// The seed's "full cycle" as `hilbench firmware --role device` measures it: from a host command's first
// byte entering the wire to the end of the firmware's last byte before the next command (needs the
// UART's speed, so the device role only). Reported in the stopped line as exchanges and
// exchange_us_mean/min/max.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>

namespace hilbench {

class ExchangeTimer {
 public:
  explicit ExchangeTimer(std::size_t group_bytes) : group_bytes_(group_bytes == 0 ? 1 : group_bytes) {}

  void after_reset() {
    host_bytes_ = 0;
    group_start_ns_ = -1;
  }
  // A host byte entering the UART at t; the first of a command closes the previous exchange.
  void host_byte(std::int64_t t, std::int64_t frame_ns) {
    if (host_bytes_++ % group_bytes_ != 0) return;
    finish(frame_ns);
    group_start_ns_ = t;
  }
  void firmware_sent(std::int64_t last_ns) { last_tx_ns_ = last_ns; }
  // Closes the exchange in progress (at the run's end, or at the next command).
  void finish(std::int64_t frame_ns) {
    if (group_start_ns_ < 0 || last_tx_ns_ < group_start_ns_) return;
    const double us = static_cast<double>(last_tx_ns_ + frame_ns - group_start_ns_) * 1e-3;
    min_us_ = count_ == 0 ? us : std::min(min_us_, us);
    max_us_ = count_ == 0 ? us : std::max(max_us_, us);
    sum_us_ += us;
    ++count_;
    group_start_ns_ = -1;
  }
  void add_stats(nlohmann::json& j) const {
    if (count_ == 0) return;
    j["exchanges"] = count_;
    j["exchange_us_mean"] = sum_us_ / static_cast<double>(count_);
    j["exchange_us_min"] = min_us_;
    j["exchange_us_max"] = max_us_;
  }

 private:
  std::size_t group_bytes_;
  std::uint64_t host_bytes_ = 0;  // since reset
  std::int64_t group_start_ns_ = -1;
  std::int64_t last_tx_ns_ = -1;
  std::uint64_t count_ = 0;
  double sum_us_ = 0, min_us_ = 0, max_us_ = 0;
};

}  // namespace hilbench
