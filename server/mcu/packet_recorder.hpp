#pragma once
// --record FILE.csv: one row per telemetry packet sent (boot packets included), written with a single
// write(2) as soon as the packet's last byte has left, so a SIGINT, SIGTERM or host disconnect loses no
// row: rows == packets sent.
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "packet_record.hpp"
#include "protocol/packet_codec.hpp"
#include "protocol/packet_layout.hpp"

namespace hilbench {

class PacketRecorder {
 public:
  // Times are written in seconds: CLOCK_MONOTONIC for wall columns; for model columns the same clock in
  // real-clock mode (epoch_ns = bench start), simulated seconds in lockstep (model_epoch_ns = 0).
  PacketRecorder(const std::filesystem::path& file, const ProtocolSpec& protocol, std::vector<std::string> firmware_columns,
                 std::int64_t wall_epoch_ns, std::int64_t model_epoch_ns);
  ~PacketRecorder();
  PacketRecorder(const PacketRecorder&) = delete;
  PacketRecorder& operator=(const PacketRecorder&) = delete;

  void write(const PacketRecord& record, bool delivered);
  [[nodiscard]] std::uint64_t rows() const;
  [[nodiscard]] static std::vector<std::string> header(const ProtocolSpec& protocol, const std::vector<std::string>& firmware_columns);

 private:
  int fd_ = -1;
  mutable std::mutex mutex_;
  PacketBuffer command_, telemetry_;
  std::size_t firmware_columns_;
  std::int64_t wall_epoch_ns_, model_epoch_ns_;
  std::uint64_t rows_ = 0;
};

}  // namespace hilbench
