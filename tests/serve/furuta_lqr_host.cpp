#include "furuta_lqr_host.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "device/device_spec.hpp"
#include "emulated/encoder_motor_firmware.hpp"
#include "plant/plant_definition.hpp"
#include "protocol/packet_layout.hpp"
#include "support/run_process.hpp"

namespace hilbench::test {

namespace {

std::string joined(const std::vector<double>& values) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : ",") + nlohmann::json(v).dump();
  return out;
}

double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [−π, π]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace

LqrGains lqr_from_cli(const std::string& preset, const std::vector<double>& Q, double R,
                      const std::vector<std::string>& extra_args) {
  std::vector<std::string> args{"lqr", "--plant", preset, "--Q", joined(Q), "--R", joined({R})};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const ProcessResult r = run_hilbench(args);
  if (r.exit_code != 0) throw std::runtime_error("hilbench lqr failed (" + std::to_string(r.exit_code) + "): " + r.err);
  const auto j = nlohmann::json::parse(r.out);
  LqrGains g;
  g.states = j.at("states").get<std::vector<std::string>>();
  const auto& K = j.at("K");
  if (K.size() != 1) throw std::runtime_error("hilbench lqr: expected one input, got K = " + K.dump());
  g.K = K.at(0).get<std::vector<double>>();
  if (g.K.size() != g.states.size()) throw std::runtime_error("hilbench lqr: K does not match the states: " + j.dump());
  return g;
}

FurutaLqrHost::FurutaLqrHost(const std::string& preset, LqrGains gains, const std::map<std::string, double>& boot_pose,
                             const std::string& wrapped_state, double derivative_filter_s)
    : FurutaLqrHost(load_device_spec(preset), std::move(gains), boot_pose, wrapped_state, derivative_filter_s) {}

FurutaLqrHost::FurutaLqrHost(const DeviceSpec& device, LqrGains gains, const std::map<std::string, double>& boot_pose,
                             const std::string& wrapped_state, double derivative_filter_s)
    : gains_(std::move(gains)),
      telemetry_(device.protocol.telemetry),
      command_(device.protocol.command),
      banner_(device.protocol.banner),
      baud_(device.protocol.baud) {
  const ProtocolSpec& protocol = device.protocol;
  const PlantDefinition& plant = device.plant;
  const std::string& preset = plant.name;
  if (command_.layout().fields().size() != 1 || command_.layout().field(0).type != FieldType::f32) {
    throw std::runtime_error(protocol.name + ": this host sends one f32 command, the layout has " +
                             std::to_string(command_.layout().fields().size()) + " field(s)");
  }
  echo_field_ = telemetry_.layout().index_of(command_.layout().field(0).name);
  time_field_ = telemetry_.layout().index_of("time");

  // The host's knowledge of its encoders: which field counts which shaft, and the counts per turn
  // (the preset's parameter, as a lab reads it off the encoder's data sheet).
  std::vector<std::string> outputs;
  for (const EncoderChannel& e : dynamic_cast<const EncoderMotorConfig&>(*device.firmware_config).encoders) {
    Channel c;
    c.field = telemetry_.layout().index_of(e.field);
    const double counts = e.counts_per_turn_param.empty() ? e.counts_per_turn : plant.model->parameters().get(e.counts_per_turn_param);
    const double direction = e.direction;
    c.rad_per_count = direction * 2.0 * std::numbers::pi / counts;
    const std::string& output = e.output;
    if (const auto at = boot_pose.find(output); at != boot_pose.end()) c.zero_rad = at->second;
    c.wrap = output == wrapped_state;
    outputs.push_back(output);
    channels_.push_back(c);
  }
  unwrapped_.assign(channels_.size(), 0.0);
  derivatives_.assign(channels_.size(), controllers::FilteredDerivative(derivative_filter_s));

  // Every LQR state must be a shaft angle or the rate of one ("theta_rad", "theta_dot_rad_s").
  for (const auto& s : gains_.states) {
    StateSource source;
    std::string angle = s;
    const std::string rate_suffix = "_dot_rad_s";
    if (s.size() > rate_suffix.size() && s.ends_with(rate_suffix)) {
      angle = s.substr(0, s.size() - rate_suffix.size()) + "_rad";
      source.derivative = true;
    }
    std::size_t i = 0;
    while (i < outputs.size() && outputs[i] != angle) ++i;
    if (i == outputs.size()) {
      throw std::runtime_error(preset + ": the host cannot measure state '" + s + "' from the encoders of protocol " +
                               protocol.name);
    }
    source.channel = i;
    sources_.push_back(source);
  }
  x_.assign(gains_.states.size(), 0.0);
}

void FurutaLqrHost::measure(std::span<const std::uint8_t> packet) {
  telemetry_.assign(packet);
  const auto time = static_cast<std::uint32_t>(telemetry_.get_unsigned(time_field_));
  const double dt_s = last_time_ ? static_cast<double>(static_cast<std::uint32_t>(time - *last_time_)) * 1e-6 : 0.0;
  last_time_ = time;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const Channel& c = channels_[i];
    unwrapped_[i] = c.zero_rad + c.rad_per_count * static_cast<double>(telemetry_.get_signed(c.field));
    // Of the unwrapped angle: no jump at ±π. The first packet (dt 0) primes the rates.
    if (!(dt_s > 0.0)) derivatives_[i].reset();
    derivatives_[i].update(unwrapped_[i], dt_s > 0.0 ? dt_s : 1.0);
  }
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    const StateSource& s = sources_[k];
    const Channel& c = channels_[s.channel];
    x_[k] = s.derivative ? derivatives_[s.channel].value() : (c.wrap ? wrap_pi(unwrapped_[s.channel]) : unwrapped_[s.channel]);
  }
}

std::vector<std::uint8_t> FurutaLqrHost::command_bytes() {
  double u = 0.0;
  for (std::size_t k = 0; k < x_.size(); ++k) u -= gains_.K[k] * x_[k];
  last_command_ = static_cast<float>(u);
  command_.set_number(0, last_command_);
  const auto b = command_.bytes();
  return {b.begin(), b.end()};
}

}  // namespace hilbench::test
