#include "uart_lines.hpp"

#include <algorithm>

namespace hilbench {

bool RxLine::deliver(const RxByte& byte) {
  if (pending_.size() >= usable_) return false;
  pending_.push_back(byte);
  return true;
}

void RxLine::take(std::size_t count, std::vector<RxByte>& out) {
  for (std::size_t i = 0; i < count && !pending_.empty(); ++i) {
    out.push_back(pending_.front());
    pending_.pop_front();
  }
}

std::size_t RxLine::clear() {
  const std::size_t n = pending_.size();
  pending_.clear();
  return n;
}

BenchNs TxLine::write(std::span<const std::uint8_t> bytes, BenchNs t, std::vector<ScheduledByte>& out) {
  for (const std::uint8_t b : bytes) {
    // Bytes that have started shifting out no longer occupy the buffer.
    while (!starts_.empty() && starts_.front() <= t) starts_.pop_front();
    if (starts_.size() >= waiting_capacity_) {
      // Full: Serial.write spins until the oldest waiting byte moves to the shift register.
      t = starts_.front();
      starts_.pop_front();
    }
    const BenchNs start = std::max(t, wire_free_at_);
    wire_free_at_ = start + byte_time_;
    starts_.push_back(start);
    out.push_back({b, wire_free_at_, nullptr});
  }
  return t;
}

void TxLine::clear(BenchNs t) {
  starts_.clear();
  wire_free_at_ = t;
}

}  // namespace hilbench
