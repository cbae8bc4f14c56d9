#pragma once
// Turns the two directions of a tapped serial line back into packets, by the device's protocol layout
// alone: the host's bytes into commands (command.size() bytes each; these protocols have no framing),
// the device's into the banner after a reset, then telemetry packets (fixed size, or lines ending in the
// text layout's terminator), each paired with the oldest command not yet answered. A reply that comes
// with no command waiting (a boot packet, a streaming firmware) is recorded without one.
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "mcu/packet_record.hpp"
#include "protocol/packet_layout.hpp"

namespace hilbench {

class PacketFramer {
 public:
  using Sink = std::function<void(PacketRecord&&)>;
  PacketFramer(const ProtocolSpec& protocol, Sink sink);

  // The device was reset (the host opened the line): expect the banner, then a boot packet.
  void device_reset();
  // `t`: host-side time of the bytes (ns since the tap started).
  void from_host(std::span<const std::uint8_t> bytes, BenchNs t);
  void from_device(std::span<const std::uint8_t> bytes, BenchNs t);

  [[nodiscard]] std::uint64_t packets() const { return next_index_; }
  [[nodiscard]] std::uint64_t banners() const { return banners_; }
  [[nodiscard]] std::size_t unanswered() const { return pending_.size(); }

 private:
  void emit(BenchNs t);
  struct Command {
    std::vector<std::uint8_t> bytes;
    BenchNs seen = 0;
  };
  const ProtocolSpec& protocol_;
  Sink sink_;
  std::vector<std::uint8_t> command_bytes_;
  std::deque<Command> pending_;
  std::vector<std::uint8_t> packet_;
  std::size_t banner_matched_ = 0;
  bool expect_banner_ = false;
  bool boot_next_ = false;
  std::uint64_t next_index_ = 0;
  std::uint64_t banners_ = 0;
};

}  // namespace hilbench
