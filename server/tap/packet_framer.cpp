#include "packet_framer.hpp"

#include <algorithm>

namespace hilbench {

PacketFramer::PacketFramer(const ProtocolSpec& protocol, Sink sink) : protocol_(protocol), sink_(std::move(sink)) {}

void PacketFramer::device_reset() {
  // Whatever was in flight died with the reset (the real MCU drops it too).
  command_bytes_.clear();
  pending_.clear();
  packet_.clear();
  banner_matched_ = 0;
  expect_banner_ = !protocol_.banner.empty();
  boot_next_ = true;
}

void PacketFramer::from_host(std::span<const std::uint8_t> bytes, BenchNs t) {
  const std::size_t size = protocol_.command.size();
  if (size == 0) return;  // a firmware that never reads serial: host bytes are passed on, not framed
  for (std::uint8_t b : bytes) {
    command_bytes_.push_back(b);
    if (command_bytes_.size() == size) {
      pending_.push_back({std::move(command_bytes_), t});
      command_bytes_.clear();
    }
  }
}

void PacketFramer::from_device(std::span<const std::uint8_t> bytes, BenchNs t) {
  const std::string& banner = protocol_.banner;
  for (std::uint8_t b : bytes) {
    if (expect_banner_) {
      if (b == static_cast<std::uint8_t>(banner[banner_matched_])) {
        if (++banner_matched_ == banner.size()) {
          expect_banner_ = false;
          banner_matched_ = 0;
          ++banners_;
        }
        continue;
      }
      // Not the banner (a device that did not reset on open): its bytes are packets from here on.
      expect_banner_ = false;
      boot_next_ = false;
      banner_matched_ = 0;
    }
    packet_.push_back(b);
    if (protocol_.telemetry_line) {
      const std::string& end = protocol_.telemetry_line->terminator();
      if (packet_.size() >= end.size() && std::equal(end.begin(), end.end(), packet_.end() - static_cast<long>(end.size()))) emit(t);
    } else if (packet_.size() == protocol_.telemetry.size()) {
      emit(t);
    }
  }
}

void PacketFramer::emit(BenchNs t) {
  PacketRecord r;
  r.index = next_index_++;
  r.boot_packet = boot_next_;
  r.telemetry = std::move(packet_);
  packet_.clear();
  if (!boot_next_ && !pending_.empty()) {
    r.command = std::move(pending_.front().bytes);
    r.command_seen_wall = pending_.front().seen;
    pending_.pop_front();
  }
  boot_next_ = false;
  // Host-side times: a tap cannot see the device's wire; the model columns repeat the host's view.
  r.command_arrival_model = r.command_seen_wall;
  r.reply_done_model = t;
  r.reply_done_wall = t;
  sink_(std::move(r));
}

}  // namespace hilbench
