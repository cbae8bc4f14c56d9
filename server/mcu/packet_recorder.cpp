#include "packet_recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "util/csv_table.hpp"

namespace hilbench {

namespace {
// 0 when written whole; else the errno (ENOSPC: the disk is full).
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}
}  // namespace

bool PacketRecorder::write_line(const std::string& line) {
  // After a failed write the file may end inside a line: nothing more is appended to it, so every line
  // before that one is whole.
  if (write_failed_) return false;
  if (const int error = write_all(fd_, line); error != 0) {
    // Serving goes on (the host's session is not the record's fault); said once, not per row. What
    // part of the line made it is cut off again, so the file ends with a whole line.
    write_failed_ = true;
    (void)::ftruncate(fd_, static_cast<off_t>(bytes_written_));
    std::cerr << "hilbench: --record " << file_.string() << ": " << std::strerror(error) << "; the record ends at row " << rows_
              << " (serving goes on)" << std::endl;
    return false;
  }
  bytes_written_ += line.size();
  return true;
}

std::vector<std::string> PacketRecorder::header(const ProtocolSpec& protocol, const std::vector<std::string>& firmware_columns) {
  std::vector<std::string> h{"packet", "boot", "rx_hex", "tx_hex"};
  for (const auto& f : protocol.command.fields()) h.push_back("cmd_" + f.name);
  h.insert(h.end(), firmware_columns.begin(), firmware_columns.end());
  for (const auto& f : protocol.telemetry.fields()) h.push_back(f.name);
  for (const char* c : {"cmd_arrival_model_s", "cmd_seen_wall_s", "reply_done_model_s", "reply_done_wall_s", "delivered"}) h.push_back(c);
  return h;
}

PacketRecorder::PacketRecorder(const std::filesystem::path& file, const ProtocolSpec& protocol,
                               std::vector<std::string> firmware_columns, std::int64_t wall_epoch_ns,
                               std::int64_t model_epoch_ns, nlohmann::json header)
    : file_(file), format_(protocol, firmware_columns.size(), wall_epoch_ns, model_epoch_ns) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw ConfigError("--record " + file.string() + ": " + std::strerror(errno));
  header["format"] = kFormat;
  header["wall_epoch_ns"] = wall_epoch_ns;
  header["model_epoch_ns"] = model_epoch_ns;
  std::string line = kHeaderPrefix + header.dump() + "\n";
  std::string columns;
  for (const auto& name : this->header(protocol, firmware_columns)) columns += (columns.empty() ? "" : ",") + name;
  write_line(line + columns + "\n");
}

void PacketRecorder::input(const EngineInput& in) {
  nlohmann::json j = {{"kind", engine_input_name(in.kind)}, {"t_ns", in.t}, {"horizon_ns", in.horizon}};
  switch (in.kind) {
    case EngineInput::Kind::receive:
    case EngineInput::Kind::receive_lockstep:
      j["bytes"] = hex(in.bytes);
      j["seen_wall_ns"] = in.seen_wall;
      break;
    case EngineInput::Kind::set_baud: j["baud"] = in.baud; break;
    case EngineInput::Kind::edit: j["edit"] = in.edit; break;
    default: break;
  }
  std::lock_guard lock(mutex_);
  write_line(kInputPrefix + j.dump() + "\n");
}

PacketRecorder::~PacketRecorder() {
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
  }
}

PacketRowFormat::PacketRowFormat(const ProtocolSpec& protocol, std::size_t firmware_columns, std::int64_t wall_epoch_ns,
                                 std::int64_t model_epoch_ns)
    : command_(protocol.command),
      telemetry_(protocol.telemetry),
      firmware_columns_(firmware_columns),
      wall_epoch_ns_(wall_epoch_ns),
      model_epoch_ns_(model_epoch_ns) {}

std::vector<std::string> PacketRowFormat::cells(const PacketRecord& r, bool delivered) {
  std::vector<std::string> out{std::to_string(r.index), r.boot_packet ? "1" : "0", hex(r.command), hex(r.telemetry)};
  const auto seconds = [&](std::int64_t epoch, BenchNs t) { out.push_back(format_number(static_cast<double>(epoch + t) * 1e-9)); };
  const std::size_t command_fields = command_.layout().fields().size();
  if (r.command.size() == command_.size()) {
    command_.assign(r.command);
    for (std::size_t i = 0; i < command_fields; ++i) out.push_back(format_number(command_.get_number(i)));
  } else {
    out.insert(out.end(), command_fields, std::string());
  }
  for (std::size_t i = 0; i < firmware_columns_; ++i) out.push_back(format_number(i < r.firmware_values.size() ? r.firmware_values[i] : 0.0));
  telemetry_.assign(r.telemetry);
  for (std::size_t i = 0; i < telemetry_.layout().fields().size(); ++i) out.push_back(format_number(telemetry_.get_number(i)));
  seconds(model_epoch_ns_, r.command_arrival_model);
  if (r.boot_packet) {
    out.push_back(format_number(0.0));
  } else {
    seconds(wall_epoch_ns_, r.command_seen_wall);
  }
  seconds(model_epoch_ns_, r.reply_done_model);
  seconds(wall_epoch_ns_, r.reply_done_wall);
  out.push_back(delivered ? "1" : "0");
  return out;
}

void PacketRecorder::write(const PacketRecord& r, bool delivered) {
  std::lock_guard lock(mutex_);
  const std::vector<std::string> cells = format_.cells(r, delivered);
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) line += ',';
    line += cells[i];
  }
  line += '\n';
  if (write_line(line)) ++rows_;
}

std::uint64_t PacketRecorder::rows() const {
  std::lock_guard lock(mutex_);
  return rows_;
}

}  // namespace hilbench
