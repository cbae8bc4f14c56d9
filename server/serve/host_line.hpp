#pragma once
// The serial line between the host's UART and the device's, and its one speed: the device runs at the
// engine's baud rate (the protocol file's, --baud N, or with --baud auto whatever the host sets); the host's
// speed is what its port reports. When the two differ, both directions read garbage as between two real
// UARTs (each byte turned into its 8N1 waveform and sampled at the other speed), a warning is printed once
// and the bytes are counted. The speed is re-read whenever bytes move, so a host that corrects its speed
// gets clean bytes again.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mcu/mcu_engine.hpp"

namespace hilbench {

class HostLine {
 public:
  // follow_host: --baud auto (the device takes the host's speed, so they never differ).
  HostLine(McuEngine& engine, bool follow_host) : engine_(engine), follow_host_(follow_host) {}

  // The host's speed as its port reports it now (nullopt: not observable, e.g. TCP).
  void observe(std::optional<long> host_baud);
  // Host -> MCU: what the device's UART decodes from one host write.
  [[nodiscard]] std::vector<std::uint8_t> inbound(std::span<const std::uint8_t> sent);
  // MCU -> host, in place: what the host's UART decodes from the device's bytes.
  void outbound(std::vector<ScheduledByte>& bytes);

  [[nodiscard]] bool follows_host() const { return follow_host_; }
  [[nodiscard]] std::optional<long> mismatched_host_baud() const { return mismatch_; }
  [[nodiscard]] std::uint64_t garbled_bytes() const { return garbled_; }

 private:
  void count_garbled(std::size_t bytes);  // and warn once

  McuEngine& engine_;
  bool follow_host_;
  std::optional<long> mismatch_;  // the host's speed while it differs from the device's
  std::uint64_t garbled_ = 0;     // bytes sent in either direction while mismatched
  bool warned_ = false;
};

}  // namespace hilbench
