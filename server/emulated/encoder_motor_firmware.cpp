#include "encoder_motor_firmware.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "device/config_table.hpp"
#include "faults/fault_set.hpp"
#include "protocol/packet_codec.hpp"

namespace hilbench {

namespace {


std::vector<EncoderChannel> parse_encoders(const nlohmann::json& list, const std::string& where) {
  if (!list.is_array() || list.empty()) throw ConfigError(where + ": expected a non-empty array of {field, output, counts_per_turn}");
  std::vector<EncoderChannel> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& e = list[i];
    const std::string ew = where + "[" + std::to_string(i) + "]";
    require_object(e, ew);
    reject_unknown_keys(e, {"field", "output", "counts_per_turn", "direction"}, ew);
    EncoderChannel c;
    c.field = require_string(e, "field", ew);
    c.output = require_string(e, "output", ew);
    const auto& cpt = require_key(e, "counts_per_turn", ew);
    if (cpt.is_string()) {
      c.counts_per_turn_param = cpt.get<std::string>();
    } else {
      c.counts_per_turn = require_number(cpt, ew + ".counts_per_turn");
      if (!(c.counts_per_turn >= 1)) throw ConfigError(ew + ".counts_per_turn: expected >= 1");
    }
    const double direction = number_or(e, "direction", 1, -1, 1, ew);
    if (direction != 1 && direction != -1) throw ConfigError(ew + ".direction: expected 1 or -1");
    c.direction = static_cast<int>(direction);
    out.push_back(std::move(c));
  }
  return out;
}

const ConfigTable<EncoderMotorConfig> kEncoderMotorTable{
    {
        {"timing", "command_read_us", &EncoderMotorConfig::command_read_us, 0, kConfigMax, "us", "the Serial.read() calls and the copy"},
        {"timing", "actuate_us", &EncoderMotorConfig::actuate_us, 0, kConfigMax, "us", "the sketch's maths and the driver write"},
        {"timing", "encoder_read_us", &EncoderMotorConfig::encoder_read_us, 0, kConfigMax, "us", "latching the two 32-bit counters with interrupts off"},
        {"timing", "pack_us", &EncoderMotorConfig::pack_us, 0, kConfigMax, "us", "dt, the struct copy and the first Serial.write"},
        {"boot", "bootloader_ms", &EncoderMotorConfig::bootloader_ms, 0, kConfigMax, "ms", "reset -> setup()"},
        {"boot", "setup_ms", &EncoderMotorConfig::setup_ms, 0, kConfigMax, "ms", "setup() up to Serial.begin"},
        {"actuator", "input", &EncoderMotorConfig::input, -INFINITY, INFINITY, "", "the plant input the command drives (required)"},
        {"actuator", "scale", &EncoderMotorConfig::command_scale, -kConfigMax, kConfigMax, "", "plant input per command unit"},
        {"actuator", "limit", &EncoderMotorConfig::command_limit, 0, kConfigMax, "", "|command| clamp in the firmware; 0 = none"},
    },
    {{"", "encoders", [](const nlohmann::json& value, const std::string& where, EncoderMotorConfig& c) { c.encoders = parse_encoders(value, where); },
      {"", "encoders", "array", "", "", "", "the counters: [{field, output, counts_per_turn (number or plant parameter), direction}] (required)"}}}};

HILBENCH_REGISTRATION = FirmwareRegistry::instance().add(firmware_kind<EncoderMotorConfig>({
    .name = "encoder_motor",
    .summary = "a motor-and-quadrature-encoder rig's MCU (the rotary pendulums): a voltage command in, encoder counts out",
    .table = kEncoderMotorTable,
    .faults = {Fault::sensor_stuck, Fault::sensor_noise, Fault::sensor_offset, Fault::thrust_scale},
    .create = [](const EncoderMotorConfig& config, const FirmwareSetup& setup) -> std::unique_ptr<DeviceFirmware> {
      return std::make_unique<EncoderMotorFirmware>(config, setup);
    },
}));

}  // namespace

EncoderMotorFirmware::EncoderMotorFirmware(const EncoderMotorConfig& config, const FirmwareSetup& setup)
    : CommandReplyFirmware(setup.protocol.telemetry, {config.command_read_us, config.actuate_us, config.pack_us}),
      config_(config),
      channels_(config.encoders),
      f_control_(setup.protocol.telemetry.index_of("control")) {
  if (config.input.empty()) throw ConfigError(key_path(key_path(setup.where, "actuator"), "input") + ": missing key (the plant input the command drives)");
  if (channels_.empty()) throw ConfigError(key_path(setup.where, "encoders") + ": missing key (the encoder counters)");
  for (auto& c : channels_) c.field_index = setup.protocol.telemetry.index_of(c.field);
  last_counts_.assign(channels_.size(), 0);
}

std::vector<std::string> EncoderMotorFirmware::record_columns() const {
  std::vector<std::string> columns{"applied_" + config_.input};
  for (const auto& c : channels_) columns.push_back(c.output + "_true");
  return columns;
}

BenchNs EncoderMotorFirmware::bootloader_duration() const { return from_ms(config_.bootloader_ms); }
BenchNs EncoderMotorFirmware::setup_duration() const { return from_ms(config_.setup_ms); }

void EncoderMotorFirmware::write_actuator(McuPorts& ports, BenchNs t, double command) {
  PlantSimulator& plant = ports.plant_at(t);
  if (!input_index_) {
    const std::size_t index = index_of_signal(plant.model().input_specs(), config_.input);
    if (index >= plant.model().input_specs().size()) {
      throw ConfigError("firmware.actuator.input: the plant has no input \"" + config_.input + "\"");
    }
    input_index_ = index;
  }
  if (!std::isfinite(command)) command = 0.0;  // the sketch's float maths: a NaN drives nothing
  if (config_.command_limit > 0) command = std::clamp(command, -config_.command_limit, config_.command_limit);
  // A weak motor (thrust_scale, the generic actuator-gain fault) delivers that share of the command.
  if (const ActiveFault* weak = ports.faults().find(Fault::thrust_scale)) command *= weak->number("scale");
  applied_ = command * config_.command_scale;
  std::vector<double> u(plant.inputs().begin(), plant.inputs().end());
  u[*input_index_] = applied_;
  plant.set_inputs(u);
}

void EncoderMotorFirmware::zero_counters(McuPorts& ports, BenchNs t) {
  const PlantSimulator& plant = ports.plant_at(t);
  const std::vector<double> y = plant.outputs();
  for (auto& c : channels_) {
    c.output_index = index_of_signal(plant.model().output_specs(), c.output);
    if (c.output_index >= y.size()) throw ConfigError("firmware.encoders: the plant has no output \"" + c.output + "\"");
    double cpt = c.counts_per_turn;
    if (!c.counts_per_turn_param.empty()) cpt = plant.model().parameters().get(c.counts_per_turn_param);
    c.encoder = QuadratureEncoder{cpt, y[c.output_index], c.direction};
  }
}

std::vector<SetupStep> EncoderMotorFirmware::setup_steps() {
  // The counters start at zero where the shafts are when setup() runs (the pendulum hanging at rest).
  return {{0, [this](McuPorts& ports, BenchNs t) { zero_counters(ports, t); }}};
}

void EncoderMotorFirmware::on_reset(McuPorts& ports, BenchNs t) {
  write_actuator(ports, t, 0.0);  // reset: the driver's command input goes to zero
  stuck_ = false;
  std::fill(last_counts_.begin(), last_counts_.end(), 0);
}

void EncoderMotorFirmware::actuate(McuPorts& ports, BenchNs t, std::span<const std::uint8_t> command) {
  float value = 0.0f;
  std::memcpy(&value, command.data(), sizeof value);
  write_actuator(ports, t, value);
}

void EncoderMotorFirmware::sample(McuPorts& ports, CycleIo& io) {
  io.sensor_instant = io.t + from_us(config_.encoder_read_us * 0.5);
  const PlantSimulator& plant = ports.plant_at(io.sensor_instant);
  const std::vector<double> y = plant.outputs();
  const FaultSet& faults = ports.faults();
  if (faults.active(Fault::sensor_stuck) && !stuck_) stuck_counts_ = last_counts_;
  stuck_ = faults.active(Fault::sensor_stuck);
  io.record_values = {applied_};
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const auto& c = channels_[i];
    double angle = y[c.output_index];
    io.record_values.push_back(angle);
    // Measurement faults in degrees of shaft angle, as for the AeroShield's sensor.
    constexpr double kDeg = std::numbers::pi / 180.0;
    if (const ActiveFault* offset = faults.find(Fault::sensor_offset)) angle += offset->number("deg") * kDeg;
    if (const ActiveFault* noise = faults.find(Fault::sensor_noise)) angle += noise->number("sd_deg") * kDeg * ports.rng().normal();
    last_counts_[i] = stuck_ ? stuck_counts_[i] : c.encoder.count(angle);
  }
  io.t += from_us(config_.encoder_read_us);
  PacketBuffer& p = *io.telemetry;
  for (std::size_t i = 0; i < channels_.size(); ++i) p.set_number(channels_[i].field_index, last_counts_[i]);
  p.set_raw(f_control_, io.command.first(4));
}

nlohmann::json EncoderMotorFirmware::state_json() const {
  nlohmann::json counts = nlohmann::json::object();
  for (std::size_t i = 0; i < channels_.size(); ++i) counts[channels_[i].field] = last_counts_[i];
  return {{"applied_" + config_.input, applied_}, {"counts", counts}, {"sensor_stuck", stuck_}};
}

}  // namespace hilbench
