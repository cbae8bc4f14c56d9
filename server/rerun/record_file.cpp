#include "record_file.hpp"

#include <array>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "mcu/packet_recorder.hpp"

namespace hilbench {

namespace {

constexpr std::array kInputKinds{EngineInput::Kind::power_on,    EngineInput::Kind::host_opened,      EngineInput::Kind::host_closed,
                                 EngineInput::Kind::reset,       EngineInput::Kind::receive,          EngineInput::Kind::receive_lockstep,
                                 EngineInput::Kind::listen_until, EngineInput::Kind::set_baud,        EngineInput::Kind::edit};

std::int64_t integer(const nlohmann::json& j, const std::string& key, const std::string& where) {
  const nlohmann::json& v = require_key(j, key, where);
  if (!v.is_number_integer()) throw ConfigError(key_path(where, key) + ": expected an integer (nanoseconds), got " + json_type_name(v));
  return v.get<std::int64_t>();
}

std::vector<std::uint8_t> parse_hex(const std::string& text, const std::string& where) {
  if (text.size() % 2 != 0) throw ConfigError(where + ": odd number of hex digits");
  std::vector<std::uint8_t> out;
  out.reserve(text.size() / 2);
  const auto digit = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw ConfigError(where + ": '" + std::string(1, c) + "' is not a hex digit");
  };
  for (std::size_t i = 0; i < text.size(); i += 2) out.push_back(static_cast<std::uint8_t>(digit(text[i]) * 16 + digit(text[i + 1])));
  return out;
}

EngineInput parse_input(const nlohmann::json& j, const std::string& where) {
  require_object(j, where);
  const std::string kind = require_string(j, "kind", where);
  EngineInput in;
  bool known = false;
  for (const auto k : kInputKinds) {
    if (kind == engine_input_name(k)) {
      in.kind = k;
      known = true;
    }
  }
  if (!known) {
    throw ConfigError(key_path(where, "kind") + ": unknown input '" + kind + "' (known: " +
                      join(kInputKinds, [](EngineInput::Kind k) { return std::string(engine_input_name(k)); }) + ")");
  }
  in.t = integer(j, "t_ns", where);
  in.horizon = integer(j, "horizon_ns", where);
  switch (in.kind) {
    case EngineInput::Kind::receive:
    case EngineInput::Kind::receive_lockstep:
      in.bytes = parse_hex(require_string(j, "bytes", where), key_path(where, "bytes"));
      in.seen_wall = integer(j, "seen_wall_ns", where);
      break;
    case EngineInput::Kind::set_baud: in.baud = static_cast<long>(integer(j, "baud", where)); break;
    case EngineInput::Kind::edit: {
      in.edit = require_object_key(j, "edit", where);
      if (in.edit.contains("control") == in.edit.contains("state")) {
        throw ConfigError(key_path(where, "edit") + ": expected exactly one of 'control' (a request) or 'state' (the plant's true state)");
      }
      break;
    }
    default: break;
  }
  return in;
}

}  // namespace

RecordFile read_record_file(const std::filesystem::path& file) {
  RecordFile r;
  r.file = file;
  r.table = read_csv(file);
  const std::string name = file.string();
  const std::string header_prefix = PacketRecorder::kHeaderPrefix;
  const std::string input_prefix = PacketRecorder::kInputPrefix;
  if (r.table.comments.empty() || r.table.comments.front().first != 1 || !r.table.comments.front().second.starts_with(header_prefix)) {
    throw ConfigError(name + ":1: not a packet record with a header: a rerun needs line 1 to be '" + header_prefix +
                      "{...}' (the seed, options, plant hash and version); records from `serve --record` and scenario runs have it since "
                      "hilbench 0.1.0 (this one may be older, a scenario's trace.csv, or not from hilbench)");
  }
  for (const auto& [line, text] : r.table.comments) {
    const std::string where = name + ":" + std::to_string(line);
    const bool is_header = text.starts_with(header_prefix);
    const bool is_input = text.starts_with(input_prefix);
    if (!is_header && !is_input) continue;  // a note a user added
    if (is_header && line != 1) throw ConfigError(where + ": a second record header (two records concatenated?)");
    nlohmann::json j;
    try {
      j = parse_json_text(text.substr(is_header ? header_prefix.size() : input_prefix.size()));
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": the " + (is_header ? "header" : "journal line") + " is not JSON: " + e.what());
    }
    if (is_header) {
      // A tap record saw a real device's wire, not an emulated MCU's inputs: there is nothing to replay.
      // Compared as JSON: value("source", "") throws on a source that is not a string.
      if (j.is_object() && j.contains("source") && j.at("source") == "tap") {
        const auto tty = j.find("device_tty");
        throw ConfigError(where + ": a tap record (hilbench tap, from the real device " + (tty != j.end() && tty->is_string() ? tty->get<std::string>() : "?") +
                          "): it has no engine journal, so it cannot be rerun; fit a twin to it with hilbench identify --data " + file.string());
      }
      r.header = parse_record_header(j, where + ": header");
    } else {
      r.journal.push_back({parse_input(j, where + ": in"), line});
    }
  }
  if (r.journal.empty()) throw ConfigError(name + ": no journal ('" + input_prefix + "' lines): nothing to rerun");
  // The telemetry bytes a rerun compares field by field.
  const std::size_t tx_hex = r.table.column("tx_hex");
  for (std::size_t k = 0; k < r.table.rows.size(); ++k) {
    (void)parse_hex(r.table.rows[k][tx_hex], name + ":" + std::to_string(r.table.line_numbers[k]) + ": column 'tx_hex'");
  }
  return r;
}

}  // namespace hilbench
