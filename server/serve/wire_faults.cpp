#include "wire_faults.hpp"

#include <algorithm>

namespace hilbench {

WireFaults::WireFaults(const FaultSet& faults, std::uint64_t seed) : faults_(faults), rng_(seed ^ 0x9e3779b97f4a7c15ull) {}

std::vector<std::uint8_t> WireFaults::inbound(std::span<const std::uint8_t> bytes) {
  std::vector<std::uint8_t> out;
  out.reserve(bytes.size());
  const ActiveFault* drop = faults_.find(Fault::rx_drop);
  const ActiveFault* corrupt = faults_.find(Fault::rx_corrupt);
  for (std::uint8_t b : bytes) {
    if (drop != nullptr && rng_.bernoulli(drop->number("p"))) {
      ++dropped_;
      continue;
    }
    if (corrupt != nullptr && rng_.bernoulli(corrupt->number("p"))) {
      b = static_cast<std::uint8_t>(b ^ (1u << (rng_.bits() % 8)));
      ++corrupted_;
    }
    out.push_back(b);
  }
  return out;
}

void WireFaults::outbound(std::vector<ScheduledByte>& bytes) {
  const ActiveFault* drop = faults_.find(Fault::tx_drop);
  const ActiveFault* corrupt = faults_.find(Fault::tx_corrupt);
  const bool delayed = reply_delay_.active(faults_);
  if (drop == nullptr && corrupt == nullptr && !delayed) return;
  BenchNs shift = -1, previous = 0;
  for (auto& b : bytes) {
    // One delay per reply (drawn at its first byte); order and spacing are kept.
    if (delayed && shift < 0) shift = from_us(reply_delay_.get(faults_, JitterSpec()).draw_us(rng_));
    if (shift > 0) b.release = std::max(previous, b.release + shift);
    previous = b.release;
    if (b.completes) shift = -1;
    if (drop != nullptr && rng_.bernoulli(drop->number("p"))) {
      b.lost = true;
      ++dropped_;
    } else if (corrupt != nullptr && rng_.bernoulli(corrupt->number("p"))) {
      b.value = static_cast<std::uint8_t>(b.value ^ (1u << (rng_.bits() % 8)));
      ++corrupted_;
    }
  }
}

std::vector<std::uint8_t> WireFaults::garbage(std::size_t count) {
  std::vector<std::uint8_t> junk(count);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng_.bits());
  return junk;
}

}  // namespace hilbench
