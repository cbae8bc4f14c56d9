#pragma once
// The wire faults serve puts between the host and any device's UART (rx/tx drop and corrupt, the reply
// delay, a garbage burst), on a random stream of their own, seeded from the session's seed, so the same
// seed gives the same damage and the device's own draws are not shifted by them.
#include <cstdint>
#include <span>
#include <vector>

#include "core/random_source.hpp"
#include "faults/fault_set.hpp"
#include "mcu/uart_lines.hpp"

namespace hilbench {

class WireFaults {
 public:
  WireFaults(const FaultSet& faults, std::uint64_t seed);

  // Host -> MCU: the bytes the device's UART receives.
  [[nodiscard]] std::vector<std::uint8_t> inbound(std::span<const std::uint8_t> bytes);
  // MCU -> host, in place: bytes lost or with a bit flipped; each reply delayed (order and spacing kept).
  void outbound(std::vector<ScheduledByte>& bytes);
  // A one-time burst of random bytes (the "garbage" fault).
  [[nodiscard]] std::vector<std::uint8_t> garbage(std::size_t count);

  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  [[nodiscard]] std::uint64_t corrupted() const { return corrupted_; }

 private:
  const FaultSet& faults_;
  RandomSource rng_;
  LiveSpec reply_delay_{Fault::reply_delay};
  std::uint64_t dropped_ = 0, corrupted_ = 0;
};

}  // namespace hilbench
