#pragma once
// --record FILE.csv: one row per telemetry packet sent (boot packets included), written with a single
// write(2) as soon as the packet's last byte has left, so a SIGINT, SIGTERM or host disconnect loses no
// row: rows == packets sent.
//
// So that a record is enough to reproduce its run anywhere (`hilbench rerun`), it also carries, as lines
// starting with '#' (CSV readers skip them: pandas comment='#', MATLAB CommentStyle '#'):
//   line 1   "# hilbench record {JSON}": the version, the plant (name, file, hash), the device's options
//            and seed, the clock and the time bases;
//   "# in {JSON}" lines, in the order they happened: every input of the MCU engine (engine_input.hpp).
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine_input.hpp"
#include "packet_record.hpp"
#include "protocol/packet_codec.hpp"
#include "protocol/packet_layout.hpp"

namespace hilbench {

// One packet's row as the record writes it, cell by cell (header()'s columns). A rerun formats its own
// packets with the same one, so equal packets give equal cells.
class PacketRowFormat {
 public:
  PacketRowFormat(const ProtocolSpec& protocol, std::size_t firmware_columns, std::int64_t wall_epoch_ns, std::int64_t model_epoch_ns);
  [[nodiscard]] std::vector<std::string> cells(const PacketRecord& record, bool delivered);

 private:
  PacketBuffer command_, telemetry_;
  std::size_t firmware_columns_;
  std::int64_t wall_epoch_ns_, model_epoch_ns_;
};

class PacketRecorder final : public EngineInputSink {
 public:
  // Times are written in seconds: CLOCK_MONOTONIC for wall columns; for model columns the same clock in
  // real-clock mode (epoch_ns = bench start), simulated seconds in lockstep (model_epoch_ns = 0).
  // `header`: what the first line carries (device.cpp: record_header()); the time bases are added to it.
  PacketRecorder(const std::filesystem::path& file, const ProtocolSpec& protocol, std::vector<std::string> firmware_columns,
                 std::int64_t wall_epoch_ns, std::int64_t model_epoch_ns, nlohmann::json header);
  ~PacketRecorder() override;
  PacketRecorder(const PacketRecorder&) = delete;
  PacketRecorder& operator=(const PacketRecorder&) = delete;

  void write(const PacketRecord& record, bool delivered);
  void input(const EngineInput& in) override;  // one "# in" line
  [[nodiscard]] std::uint64_t rows() const;
  [[nodiscard]] static std::vector<std::string> header(const ProtocolSpec& protocol, const std::vector<std::string>& firmware_columns);
  // The first line's marker, and the journal lines'.
  static constexpr const char* kHeaderPrefix = "# hilbench record ";
  static constexpr const char* kInputPrefix = "# in ";
  static constexpr int kFormat = 1;

 private:
  bool write_line(const std::string& line);

  int fd_ = -1;
  std::filesystem::path file_;
  bool write_failed_ = false;
  std::uint64_t bytes_written_ = 0;  // whole lines on disk
  mutable std::mutex mutex_;
  PacketRowFormat format_;
  std::uint64_t rows_ = 0;
};

}  // namespace hilbench
