#include "record_rerun.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <set>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "core/version.hpp"
#include "device/device.hpp"
#include "mcu/packet_recorder.hpp"
#include "serve/control_commands.hpp"

namespace hilbench {

namespace {

// A journaled control request made again: at its recorded present, on the rebuilt device. A reset and a
// garbage burst reached the engine as its own journaled inputs, so here they do nothing.
class RerunTarget final : public ControlTarget {
 public:
  explicit RerunTarget(Device& device) : device_(device) {}
  void at(BenchNs present) { present_ = present; }

  Device& device() override { return device_; }
  double plant_now_s() override {
    PlantSimulator& plant = device_.plant();
    const double now = to_seconds(present_);
    if (now > plant.time()) plant.advance_to(now);
    return plant.time();
  }
  nlohmann::json state() override { return nlohmann::json::object(); }
  BenchNs reset_mcu() override { return present_; }
  void inject_garbage(std::size_t) override {}

 private:
  Device& device_;
  BenchNs present_ = 0;
};

DeviceSpec load_rerun_spec(const RecordFile& record, const RerunOptions& options) {
  const RecordHeader& h = record.header;
  const std::string file = record.file.string();
  const std::string plant = options.plant.empty() ? h.plant : options.plant;
  DeviceSpec spec;
  try {
    spec = load_device_spec(plant);
  } catch (const ConfigError& e) {
    throw ConfigError(file + ": recorded with plant '" + h.plant + "', which cannot be loaded here (" + e.what() + ")" +
                      (options.plant.empty() ? "; give --plant with the plant file it was recorded with" : ""));
  }
  const std::string hash = plant_hash(spec.plant);
  if (hash != h.plant_hash) {
    if (!options.plant.empty() && plant != h.plant) {
      throw ConfigError(file + ": recorded with plant '" + h.plant + "' (plant hash " + h.plant_hash + "); --plant " + options.plant +
                        " is another plant (hash " + hash + "): refused, a rerun on another plant would compare nothing");
    }
    throw ConfigError(file + ": recorded with plant '" + h.plant + "' of hash " + h.plant_hash + "; the plant loaded now from " +
                      spec.plant.file.string() + " has hash " + hash +
                      " (its parameters, model or integrator changed since): refused; give --plant with the file as it was");
  }
  if (device_hash(spec) != h.device_hash) {
    throw ConfigError(file + ": recorded on device '" + h.device + "' of hash " + h.device_hash + "; device " + spec.device + " (" +
                      spec.device_file.string() + ", protocol " + spec.protocol.name + ") now has hash " + device_hash(spec) +
                      ": the MCU side changed since, refused");
  }
  return spec;
}

std::optional<double> as_number(const std::string& text) { return parse_finite_double(text); }

class Comparison {
 public:
  Comparison(const RecordFile& record, const RerunOptions& options, const ProtocolSpec& protocol, RerunReport& report)
      : record_(record), options_(options), report_(report), recorded_tx_(protocol.telemetry), rerun_tx_(protocol.telemetry) {
    const CsvTable& t = record.table;
    for (const char* wall : {"cmd_seen_wall_s", "reply_done_wall_s", "delivered"}) skip_.push_back(t.column(wall));
    for (const char* model : {"cmd_arrival_model_s", "reply_done_model_s"}) time_.push_back(t.column(model));
    tx_hex_ = t.column("tx_hex");
    for (const auto& [name, tol] : options.field_tolerance) (void)t.column(name);  // a misspelt column is refused
  }

  // One row (its packet index already read) against the rerun's packet of the same index.
  void row(std::size_t r, std::uint64_t packet, const std::vector<std::string>& rerun) {
    const std::vector<std::string>& cells = record_.table.rows[r];
    const std::size_t line = record_.table.line_numbers[r];
    bool differs = false;
    const auto differ = [&](std::string field, std::string recorded, std::string got) {
      differs = true;
      if (!report_.first) report_.first = RerunDifference{packet, line, std::move(field), std::move(recorded), std::move(got)};
    };
    for (std::size_t c = 1; c < cells.size(); ++c) {
      if (std::find(skip_.begin(), skip_.end(), c) != skip_.end()) continue;
      const std::string& name = record_.table.header[c];
      if (c == tx_hex_) {
        telemetry_bytes(cells[c], rerun[c], differ);
        continue;
      }
      if (cells[c] == rerun[c]) continue;
      const bool time = std::find(time_.begin(), time_.end(), c) != time_.end();
      const double tol = time ? options_.time_tolerance_us * 1e-6 : tolerance(name);
      const auto a = as_number(cells[c]);
      const auto b = as_number(rerun[c]);
      if (tol > 0 && a && b && std::fabs(*a - *b) <= tol) {
        ++report_.within_tolerance;
        continue;
      }
      differ(name, cells[c], rerun[c]);
    }
    ++report_.packets_compared;
    if (differs) ++report_.packets_differing;
  }

  void missing(std::uint64_t packet, std::size_t line, bool in_record) {
    ++report_.packets_differing;
    if (report_.first) return;
    report_.first = in_record ? RerunDifference{packet, line, "row", "a packet", "none: the rerun's MCU sent no packet of this index"}
                              : RerunDifference{packet, 0, "row", "none (no row of this index)", "a packet the rerun's MCU sent"};
  }

 private:
  [[nodiscard]] double tolerance(const std::string& column) const {
    const auto it = options_.field_tolerance.find(column);
    return it != options_.field_tolerance.end() ? it->second : options_.tolerance;
  }

  // The telemetry bytes: a difference is named by its byte and the field it falls in, with both values.
  template <typename Differ>
  void telemetry_bytes(const std::string& recorded, const std::string& rerun, Differ& differ) {
    if (recorded == rerun) return;
    const std::size_t n = recorded_tx_.size();
    if (recorded.size() != 2 * n || rerun.size() != 2 * n) {
      differ("tx_hex", recorded, rerun);
      return;
    }
    std::vector<std::uint8_t> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {  // hex digits: read_record_file checked the record's
      a[i] = static_cast<std::uint8_t>(std::stoul(recorded.substr(2 * i, 2), nullptr, 16));
      b[i] = static_cast<std::uint8_t>(std::stoul(rerun.substr(2 * i, 2), nullptr, 16));
    }
    recorded_tx_.assign(a);
    rerun_tx_.assign(b);
    const auto& fields = recorded_tx_.layout().fields();
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const std::size_t begin = fields[f].offset, end = begin + field_size(fields[f].type);
      if (std::equal(a.begin() + static_cast<std::ptrdiff_t>(begin), a.begin() + static_cast<std::ptrdiff_t>(end),
                     b.begin() + static_cast<std::ptrdiff_t>(begin))) {
        continue;
      }
      const double x = recorded_tx_.get_number(f), y = rerun_tx_.get_number(f);
      const double tol = tolerance(fields[f].name);
      if (tol > 0 && std::fabs(x - y) <= tol) {
        ++report_.within_tolerance;
        continue;
      }
      std::size_t byte = begin;
      while (byte < end && a[byte] == b[byte]) ++byte;
      differ("tx_hex byte " + std::to_string(byte) + " (field " + fields[f].name + ")",
             format_number(x) + " (0x" + recorded.substr(2 * byte, 2) + ")", format_number(y) + " (0x" + rerun.substr(2 * byte, 2) + ")");
    }
  }

  const RecordFile& record_;
  const RerunOptions& options_;
  RerunReport& report_;
  PacketBuffer recorded_tx_, rerun_tx_;
  std::vector<std::size_t> skip_, time_;
  std::size_t tx_hex_ = 0;
};

}  // namespace

nlohmann::json RerunReport::to_json() const {
  nlohmann::json j = {{"identical", identical()},
                      {"packets_compared", packets_compared},
                      {"packets_differing", packets_differing},
                      {"within_tolerance", within_tolerance},
                      {"inputs", inputs},
                      {"wall_s", wall_s}};
  if (first) {
    j["first_difference"] = {{"packet", first->packet}, {"line", first->line}, {"field", first->field}, {"recorded", first->recorded},
                             {"rerun", first->rerun}};
  }
  if (!warning.empty()) j["warning"] = warning;
  return j;
}

RerunReport rerun_record(const RecordFile& record, const RerunOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const RecordHeader& h = record.header;
  RerunReport report;
  if (h.hilbench != hilbench_version() || h.revision != hilbench_revision()) {
    report.warning = "recorded by hilbench " + h.hilbench + " (" + h.revision + "), rerun by " + hilbench_version() + " (" +
                     hilbench_revision() + "): a difference may be a change of the bench, not of the device";
  }
  std::unique_ptr<Device> device = build_device(load_rerun_spec(record, options), h.options);
  McuEngine& engine = device->engine();
  const std::vector<std::string> columns = PacketRecorder::header(device->protocol(), engine.record_columns());
  if (record.table.header != columns) {
    throw ConfigError(record.file.string() + ":2: the columns are not those this device records (" + join(columns) + ")");
  }
  Comparison compare(record, options, device->protocol(), report);
  PacketRowFormat format(device->protocol(), engine.record_columns().size(), h.wall_epoch_ns, h.model_epoch_ns);

  std::map<std::uint64_t, std::shared_ptr<PacketRecord>> sent;
  const auto collect = [&] {
    for (const ScheduledByte& b : engine.take_scheduled()) {
      if (b.completes) sent[b.completes->index] = b.completes;
    }
  };
  RerunTarget target(*device);
  for (const JournalEntry& entry : record.journal) {
    const EngineInput& in = entry.input;
    engine.run_until(in.horizon);
    collect();
    try {
      switch (in.kind) {
        case EngineInput::Kind::power_on: engine.power_on(in.t); break;
        case EngineInput::Kind::host_opened: engine.host_opened(in.t); break;
        case EngineInput::Kind::host_closed: engine.host_closed(in.t); break;
        case EngineInput::Kind::reset: engine.reset(in.t); break;
        case EngineInput::Kind::receive: engine.receive(in.bytes, in.t, in.seen_wall); break;
        case EngineInput::Kind::receive_lockstep: engine.receive_lockstep(in.bytes, in.seen_wall); break;
        case EngineInput::Kind::listen_until: engine.listen_until(in.t); break;
        case EngineInput::Kind::set_baud: engine.set_baud(in.baud); break;
        case EngineInput::Kind::edit:
          if (in.edit.contains("control")) {
            target.at(in.t);
            (void)run_control_command(in.edit.at("control"), target);
          } else {
            const std::vector<double> x = require_numbers(in.edit.at("state"), device->plant().state().size(), "state");
            device->plant().edit_state(x);
          }
          break;
      }
    } catch (const ConfigError& e) {
      throw ConfigError(record.file.string() + ":" + std::to_string(entry.line) + ": the journaled input does not apply to the rebuilt device: " +
                        e.what());
    }
    collect();
    ++report.inputs;
  }
  // The packets still being built when the record ended (the last replies of a real-clock run).
  double last_reply_s = 0;
  for (const auto& cells : record.table.rows) {
    if (const auto s = parse_finite_double(cells[record.table.column("reply_done_model_s")])) last_reply_s = std::max(last_reply_s, *s);
  }
  const BenchNs last_reply = static_cast<BenchNs>(std::llround(last_reply_s * 1e9)) - h.model_epoch_ns;
  engine.run_until(h.options.lockstep_ts_s > 0 ? std::numeric_limits<BenchNs>::max() : last_reply + kNsPerS);
  collect();

  std::uint64_t last_index = 0;
  std::set<std::uint64_t> rows_seen;
  for (std::size_t r = 0; r < record.table.rows.size(); ++r) {
    const auto& cells = record.table.rows[r];
    const auto index = parse_finite_double(cells.front());
    if (!index || *index < 0 || *index != std::floor(*index) || *index >= 0x1p64) {  // 0x1p64: no uint64 holds it
      throw ConfigError(record.file.string() + ":" + std::to_string(record.table.line_numbers[r]) + ": column 'packet': '" + cells.front() +
                        "' is not a packet index");
    }
    const auto packet = static_cast<std::uint64_t>(*index);
    last_index = std::max(last_index, packet);
    rows_seen.insert(packet);
    const auto it = sent.find(packet);
    if (it == sent.end()) {
      compare.missing(packet, record.table.line_numbers[r], true);
      continue;
    }
    compare.row(r, packet, format.cells(*it->second, true));
  }
  // A packet the rerun sent inside the record's span that has no row (one deleted, or never sent).
  for (const auto& [index, packet] : sent) {
    if (index <= last_index && !rows_seen.contains(index)) compare.missing(index, 0, false);
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

}  // namespace hilbench
