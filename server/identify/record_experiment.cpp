#include "record_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "emulated/pwm_conversion.hpp"
#include "mcu/packet_recorder.hpp"
#include "util/csv_table.hpp"

namespace hilbench {

namespace {

constexpr double kUsToS = 1e-6;

bool has_column(const CsvTable& table, const std::string& name) {
  return std::find(table.header.begin(), table.header.end(), name) != table.header.end();
}

// The µs telemetry clock as seconds from the first row, unwrapped (a u32 wraps after 71.6 minutes).
std::vector<double> unwrapped_seconds(const std::vector<double>& micros) {
  std::vector<double> out;
  double offset = 0.0;
  for (std::size_t k = 0; k < micros.size(); ++k) {
    if (k > 0 && micros[k] < micros[k - 1] - 2147483648.0) offset += 4294967296.0;
    out.push_back((micros[k] + offset - micros.front()) * kUsToS);
  }
  return out;
}

double json_number_or(const nlohmann::json& j, std::initializer_list<const char*> path, double fallback) {
  const nlohmann::json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return fallback;
    at = &(*at)[key];
  }
  return at->is_number() ? at->get<double>() : fallback;
}

std::string json_string_or(const nlohmann::json& j, std::initializer_list<const char*> path, const std::string& fallback) {
  const nlohmann::json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return fallback;
    at = &(*at)[key];
  }
  return at->is_string() ? at->get<std::string>() : fallback;
}

// Where the shafts were when the MCU last booted (its setup() zeroes the counters there; the AS5600's
// zero is the resting angle). A record of serve or of a scenario journals every state the bench placed
// ("# in" edits with a state, e.g. a scenario's boot_state) before the power-on, open or reset that booted
// the MCU; with none, the simulator's own start, all states 0 (a served Furuta boots upright). A tap record
// has no journal: a real rig boots at rest, hanging.
std::vector<double> boot_state(const CsvTable& table, const PlantModel& model) {
  const std::size_t n = model.state_specs().size();
  std::vector<double> hanging(n, 0.0);
  for (const auto& point : model.operating_points()) {
    if (point.name == "hanging" && point.state.size() == n) hanging = point.state;
  }
  const std::string prefix = PacketRecorder::kInputPrefix;
  bool journal = false;
  std::vector<double> placed(n, 0.0), at_boot(n, 0.0);
  for (const auto& [line, text] : table.comments) {
    if (text.rfind(prefix, 0) != 0) continue;
    const nlohmann::json in = nlohmann::json::parse(text.substr(prefix.size()), nullptr, false);
    if (!in.is_object() || !in.contains("kind") || !in["kind"].is_string()) continue;
    journal = true;
    const std::string kind = in["kind"].get<std::string>();
    if (kind == "edit" && in.contains("edit") && in["edit"].is_object() && in["edit"].contains("state")) {
      const auto& x = in["edit"]["state"];
      if (x.is_array() && x.size() == n && std::all_of(x.begin(), x.end(), [](const auto& v) { return v.is_number(); })) {
        for (std::size_t i = 0; i < n; ++i) placed[i] = x[i].template get<double>();
      }
    } else if (kind == "power_on" || kind == "open" || kind == "reset") {
      at_boot = placed;
    }
  }
  return journal ? at_boot : hanging;
}

}  // namespace

bool is_packet_record(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string first;
  return in && std::getline(in, first) && first.rfind(PacketRecorder::kHeaderPrefix, 0) == 0;
}

IdentExperiment read_record_experiment(const std::filesystem::path& file, const DeviceSpec& device,
                                       const std::vector<ChannelRequest>& requests) {
  const CsvTable table = read_csv(file);
  const PlantModel& model = *device.plant.model;
  IdentExperiment e;
  e.source = file.string();
  nlohmann::json header;
  if (!table.comments.empty()) {
    const std::string& line = table.comments.front().second;
    header = nlohmann::json::parse(line.substr(std::string(PacketRecorder::kHeaderPrefix).size()), nullptr, false);
  }
  if (header.is_discarded() || !header.is_object()) throw ConfigError(e.source + ":1: the packet record's header is not JSON");
  e.kind = json_string_or(header, {"source"}, "serve") + " record";
  const std::string recorded_device = json_string_or(header, {"device"}, device.device);
  if (recorded_device != device.device) {
    throw ConfigError(e.source + ":1: recorded from device '" + recorded_device + "', but --plant " + device.plant.name +
                      " is served as device '" + device.device + "'");
  }
  for (const char* needed : {"boot", "control_time"}) {
    if (!has_column(table, needed)) throw ConfigError(e.source + ": no column '" + std::string(needed) + "' (not a packet record of " + device.device + ")");
  }
  // The last boot's rows.
  const std::vector<double> boot = table.numeric_column("boot");
  std::size_t first = 0;
  for (std::size_t k = 0; k < boot.size(); ++k) {
    if (boot[k] != 0.0) first = k;
  }
  const auto tail = [&](const std::vector<double>& all) { return std::vector<double>(all.begin() + static_cast<long>(first), all.end()); };
  const std::vector<double> t_act = unwrapped_seconds(tail(table.numeric_column("control_time")));
  const std::size_t n = t_act.size();

  // Inputs.
  const std::string firmware = device.firmware != nullptr ? device.firmware->name : "";
  const auto& in_specs = model.input_specs();
  std::vector<std::vector<double>> input_columns(in_specs.size());
  for (std::size_t i = 0; i < in_specs.size(); ++i) {
    if (has_column(table, in_specs[i].name)) input_columns[i] = tail(table.numeric_column(in_specs[i].name));
  }
  const bool need_decoding = std::any_of(input_columns.begin(), input_columns.end(), [](const auto& c) { return c.empty(); });
  if (need_decoding) {
    if (!has_column(table, "cmd_control")) throw ConfigError(e.source + ": no column 'cmd_control' nor '" + in_specs[0].name + "' to read the input from");
    // A boot packet has no command: the firmware's actuator is off (cmd_control is empty there).
    std::vector<double> command(n, 0.0);
    const std::size_t column = table.column("cmd_control");
    for (std::size_t k = 0; k < n; ++k) {
      const std::string& cell = table.rows[first + k][column];
      if (cell.empty()) continue;
      char* end = nullptr;
      command[k] = std::strtod(cell.c_str(), &end);
      if (end != cell.c_str() + cell.size()) {
        throw ConfigError(e.source + ":" + std::to_string(table.line_numbers[first + k]) + ": column 'cmd_control': '" + cell + "' is not a number");
      }
      if (!std::isfinite(command[k])) command[k] = 0.0;  // NaN/Inf commands: PWM 0 in both conversions
    }
    if (firmware == "aeroshield") {
      const double full_scale = json_number_or(device.device_json, {"actuator", "full_scale_vrms"}, 3.7);
      const PwmMode mode = parse_pwm_mode(json_string_or(device.device_json, {"actuator", "pwm"}, "saturate"), e.source);
      for (double& c : command) c = full_scale * std::sqrt(percent_to_pwm(static_cast<float>(c), mode) / 255.0);
      input_columns[0] = command;
    } else if (firmware == "encoder_motor") {
      const std::string input = json_string_or(device.device_json, {"actuator", "input"}, in_specs[0].name);
      const std::size_t i = index_of_signal(in_specs, input);
      if (i >= in_specs.size()) throw ConfigError(device.device_file.string() + ": actuator.input '" + input + "' is not an input of the model");
      // As the firmware writes the driver: clamped to actuator.limit (0: none), times actuator.scale
      // (defaults of EncoderMotorConfig).
      const double limit = json_number_or(device.device_json, {"actuator", "limit"}, 0.0);
      const double scale = json_number_or(device.device_json, {"actuator", "scale"}, 1.0);
      for (double& c : command) c = (limit > 0.0 ? std::clamp(c, -limit, limit) : c) * scale;
      input_columns[i] = command;
    } else {
      throw ConfigError(e.source + ": cannot decode the commands of firmware '" + firmware + "' into plant inputs (known: aeroshield, encoder_motor)");
    }
    for (auto& c : input_columns) {
      if (c.empty()) c.assign(n, 0.0);
    }
  }

  // Measured channels, and when each is latched after the actuator write.
  double sensor_delay_s = 0.0;
  std::vector<ChannelRequest> wanted = requests;
  const ParameterSet& p = model.parameters();
  if (firmware == "aeroshield") {
    sensor_delay_s = json_number_or(device.device_json, {"timing", "i2c_read_us"}, 0.0) *
                     json_number_or(device.device_json, {"timing", "i2c_sample_fraction"}, 0.5) * kUsToS;
    if (wanted.empty()) wanted.push_back({"output", "theta_rad", std::numbers::pi / 180.0, 0.0});
  } else if (firmware == "encoder_motor") {
    // The firmware latches the counters half-way through its encoder read (EncoderMotorFirmware::sample;
    // 8 µs is EncoderMotorConfig's default).
    sensor_delay_s = 0.5 * json_number_or(device.device_json, {"timing", "encoder_read_us"}, 8.0) * kUsToS;
    if (wanted.empty() && device.device_json.contains("encoders") && device.device_json["encoders"].is_array()) {
      for (const auto& enc : device.device_json["encoders"]) {
        const std::string field = json_string_or(enc, {"field"}, "");
        const std::string output = json_string_or(enc, {"output"}, "");
        if (field.empty() || output.empty() || !enc.contains("counts_per_turn")) continue;
        // counts_per_turn is a number or the name of a plant parameter, as the firmware reads it.
        const auto& cpt_json = enc["counts_per_turn"];
        const double cpt = cpt_json.is_string() ? p.get(cpt_json.get<std::string>()) : json_number_or(enc, {"counts_per_turn"}, NAN);
        if (!(cpt >= 1.0)) throw ConfigError(device.device_file.string() + ": encoder '" + field + "': counts_per_turn must be >= 1");
        const double direction = json_number_or(enc, {"direction"}, 1.0) < 0 ? -1.0 : 1.0;
        // A quadrature counter floors (QuadratureEncoder::count): count n means the shaft is in
        // [n, n+1) resolutions from its zero, so the bin's middle, n + 1/2, is the unbiased angle.
        wanted.push_back({field, output, direction * 2.0 * std::numbers::pi / cpt, 0.5});
      }
    }
  }
  if (wanted.empty()) throw ConfigError(e.source + ": no measured signal known for device " + device.device + "; name one with --measured COLUMN=SIGNAL");
  // The counters and the AS5600 read zero where the shafts were at boot: that state is the offset.
  const std::vector<double> rest = boot_state(table, model);
  for (const auto& request : wanted) {
    if (!has_column(table, request.column)) {
      throw ConfigError(e.source + ": no measured column '" + request.column + "' (columns: " + join(table.header, ", ") + ")");
    }
    MeasuredChannel channel{.column = request.column, .signal = request.signal, .scale = request.scale, .values = {}, .start = {}};
    resolve_signal(model, channel, e.source + ": --measured " + request.column);
    if (channel.is_state) channel.offset = rest[channel.index];
    const std::vector<double> raw = tail(table.numeric_column(request.column));
    for (double v : raw) channel.values.push_back(request.scale * (v + request.count_offset) + channel.offset);
    if (request.count_offset != 0.0 && !raw.empty() && raw.front() == 0.0) channel.start = channel.offset;
    e.channels.push_back(std::move(channel));
  }
  for (std::size_t k = 0; k < n; ++k) {
    e.input_start_s.push_back(t_act[k]);
    e.sample_s.push_back(t_act[k] + sensor_delay_s);
    std::vector<double> u;
    for (const auto& c : input_columns) u.push_back(c[k]);
    e.inputs.push_back(std::move(u));
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (!(e.input_start_s[k] > e.input_start_s[k - 1])) {
      throw ConfigError(e.source + ":" + std::to_string(table.line_numbers[first + k]) + ": control_time does not increase");
    }
    e.sample_s[k - 1] = std::min(e.sample_s[k - 1], e.input_start_s[k]);
  }
  e.score_end = n;
  return e;
}

}  // namespace hilbench
