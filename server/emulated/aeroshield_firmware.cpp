#include "aeroshield_firmware.hpp"

#include <cmath>
#include <cstring>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "device/config_table.hpp"
#include "protocol/packet_codec.hpp"

namespace hilbench {

namespace {


const ConfigTable<AeroShieldConfig> kAeroShieldTable{{
    {"timing", "command_read_us", &AeroShieldConfig::command_read_us, 0, kConfigMax, "us", "four Serial.read() calls and the union copy"},
    {"timing", "actuate_us", &AeroShieldConfig::actuate_us, 0, kConfigMax, "us", "the support library's float maths and analogWrite"},
    {"timing", "i2c_read_us", &AeroShieldConfig::i2c_read_us, 0, kConfigMax, "us", "the AS5600 angle read at 100 kHz (seed 1.4, oscilloscope)"},
    {"timing", "i2c_sample_fraction", &AeroShieldConfig::i2c_sample_fraction, 0, 1, "", "where in the transaction the angle is latched"},
    {"timing", "adc_us", &AeroShieldConfig::adc_us, 0, kConfigMax, "us", "analogRead(A3)"},
    {"timing", "pack_us", &AeroShieldConfig::pack_us, 0, kConfigMax, "us", "dt, the struct copy and the first Serial.write"},
    {"boot", "bootloader_ms", &AeroShieldConfig::bootloader_ms, 0, kConfigMax, "ms", "reset -> setup() (the Uno's optiboot wait)"},
    {"boot", "calibration_ms", &AeroShieldConfig::calibration_ms, 0, kConfigMax, "ms", "two 200 ms waits while ZPOS/MPOS are programmed"},
    {"boot", "beeps", &AeroShieldConfig::beeps, 0, 100, "", "motor beeps at the end of setup()"},
    {"boot", "beep_on_ms", &AeroShieldConfig::beep_on_ms, 0, kConfigMax, "ms", "each beep's PWM-on time"},
    {"boot", "beep_off_ms", &AeroShieldConfig::beep_off_ms, 0, kConfigMax, "ms", "the pause after each beep"},
    {"boot", "beep_pwm", &AeroShieldConfig::beep_pwm, 0, 255, "", "the beeps' PWM duty"},
    {"sensor", "magnet_rest_deg", &AeroShieldConfig::magnet_rest_deg, -360, 720, "deg", "where the magnet points with the pendulum hanging"},
    {"sensor", "range_below_deg", &AeroShieldConfig::range_below_deg, 0, 360, "deg", "AS5600 range programmed under the resting angle"},
    {"sensor", "range_above_deg", &AeroShieldConfig::range_above_deg, 0, 360, "deg", "AS5600 range programmed over the resting angle"},
    {"potentiometer", "default_percent", &AeroShieldConfig::potentiometer_percent, 0, 100, "%", "the knob at power-on"},
    {"actuator", "full_scale_vrms", &AeroShieldConfig::full_scale_vrms, 0, kConfigMax, "V", "U = full_scale_vrms * sqrt(PWM / 255)"},
    {"actuator", "pwm", &AeroShieldConfig::pwm, -INFINITY, INFINITY, "", "percent -> PWM: saturate (the seed's text) or avr (the published sketch's wrap-around)",
     "saturate|avr"},
}};

HILBENCH_REGISTRATION = FirmwareRegistry::instance().add(firmware_kind<AeroShieldConfig>({
    .name = "aeroshield",
    .summary = "the AeroShield's Uno: PWM on D5, AS5600 over I2C, potentiometer on A3 (docs/reference/aeroshield-mcu.md section 2)",
    .table = kAeroShieldTable,
    .options = {DeviceOption::i2c_read_us, DeviceOption::i2c_jitter, DeviceOption::pwm},
    .faults = {Fault::sensor_stuck, Fault::sensor_noise, Fault::sensor_offset, Fault::i2c_failure, Fault::magnet_lost,
               Fault::thrust_scale, Fault::pwm_stuck, Fault::i2c_delay},
    .create = [](const AeroShieldConfig& config, const FirmwareSetup& setup) -> std::unique_ptr<DeviceFirmware> {
      return std::make_unique<AeroShieldFirmware>(config, setup);
    },
}));

}  // namespace

AeroShieldFirmware::AeroShieldFirmware(const AeroShieldConfig& config, const FirmwareSetup& setup)
    : CommandReplyFirmware(setup.protocol.telemetry, {config.command_read_us, config.actuate_us, config.pack_us}),
      config_(config),
      potentiometer_percent_(config.potentiometer_percent),
      f_output_(setup.protocol.telemetry.index_of("output")),
      f_control_(setup.protocol.telemetry.index_of("control")),
      f_pot_(setup.protocol.telemetry.index_of("potentiometer")) {
  const DeviceOptions& o = setup.options;
  const double nominal_i2c = o.i2c_read_us.value_or(config.i2c_read_us);
  // An option's value is named by its flag in messages (the device file's own values were checked on reading).
  const auto flag = [](DeviceOption option) { return std::string(device_option_info(option).flag); };
  if (!(nominal_i2c >= 0)) throw ConfigError(flag(DeviceOption::i2c_read_us) + ": expected a number >= 0");
  i2c_duration_ = o.i2c_jitter ? JitterSpec::parse(*o.i2c_jitter, nominal_i2c, flag(DeviceOption::i2c_jitter)) : JitterSpec::fixed(nominal_i2c);
  pwm_mode_ = parse_pwm_mode(o.pwm.value_or(config.pwm), flag(DeviceOption::pwm));
  settings_ = {
      {"i2c_read_us", format_number(nominal_i2c), setup.source(o.i2c_read_us.has_value(), "--i2c-us", "timing", "i2c_read_us")},
      {"i2c_jitter", o.i2c_jitter.value_or("fixed"), o.i2c_jitter ? "--i2c-jitter" : "built-in"},
      {"pwm", o.pwm.value_or(config.pwm), setup.source(o.pwm.has_value(), "--pwm", "actuator", "pwm")},
  };
}

std::vector<std::string> AeroShieldFirmware::record_columns() const {
  return {"pwm", "u_vrms", "theta_true_rad", "omega_true_rad_s", "as5600_angle"};
}

BenchNs AeroShieldFirmware::bootloader_duration() const { return from_ms(config_.bootloader_ms); }

BenchNs AeroShieldFirmware::setup_duration() const {
  return from_ms(config_.calibration_ms + config_.beeps * (config_.beep_on_ms + config_.beep_off_ms));
}

void AeroShieldFirmware::write_pwm(McuPorts& ports, BenchNs t, std::uint8_t pwm) {
  const FaultSet& faults = ports.faults();
  if (const ActiveFault* stuck = faults.find(Fault::pwm_stuck)) pwm = static_cast<std::uint8_t>(stuck->number("value"));
  pwm_ = pwm;
  const ActiveFault* weak = faults.find(Fault::thrust_scale);
  const double u = config_.motor_vrms(pwm, weak != nullptr ? weak->number("scale") : 1.0);
  PlantSimulator& plant = ports.plant_at(t);
  plant.set_inputs(std::span<const double>(&u, 1));
}

void AeroShieldFirmware::sample_magnet(McuPorts& ports, BenchNs t) {
  if (ports.faults().active(Fault::magnet_lost)) {
    // No field: STATUS loses MD; the CORDIC output is meaningless, modelled as holding its last value.
    sensor_.set_magnet_field(As5600MagnetField::lost());
    return;
  }
  if (!sensor_.magnet_field().detected) sensor_.set_magnet_field(As5600MagnetField::nominal());
  sensor_.set_magnet_angle(config_.magnet_angle_rad(ports.plant_at(t).state()[0]));
}

std::vector<SetupStep> AeroShieldFirmware::setup_steps() {
  std::vector<SetupStep> steps;
  // Calibration: with the pendulum wherever it hangs, program ZPOS/MPOS around it, wait, and take the
  // ANGLE that all later readings are relative to.
  steps.push_back({0, [this](McuPorts& ports, BenchNs t) {
                     sample_magnet(ports, t);
                     program_range_around(sensor_, config_.calibration());
                   }});
  steps.push_back({from_ms(config_.calibration_ms), [this](McuPorts& ports, BenchNs t) {
                     sample_magnet(ports, t);
                     angle_at_boot_ = sensor_.read_angle();
                   }});
  // Three short motor beeps: PWM 1 for 200 ms, off for 200 ms (they nudge the pendulum very slightly).
  double at = config_.calibration_ms;
  for (int i = 0; i < config_.beeps; ++i) {
    const auto on = static_cast<std::uint8_t>(config_.beep_pwm);
    steps.push_back({from_ms(at), [this, on](McuPorts& ports, BenchNs t) { write_pwm(ports, t, on); }});
    at += config_.beep_on_ms;
    steps.push_back({from_ms(at), [this](McuPorts& ports, BenchNs t) { write_pwm(ports, t, 0); }});
    at += config_.beep_off_ms;
  }
  return steps;
}

void AeroShieldFirmware::on_reset(McuPorts& ports, BenchNs t) {
  write_pwm(ports, t, 0);  // reset puts D5 in high impedance: the motor driver turns off
  sensor_ = As5600();      // the sketch re-programs the sensor's range at every boot
  angle_at_boot_ = 0;
}

void AeroShieldFirmware::actuate(McuPorts& ports, BenchNs t, std::span<const std::uint8_t> command) {
  float control = 0.0f;
  std::memcpy(&control, command.data(), sizeof control);  // little-endian AVR float, as received
  write_pwm(ports, t, percent_to_pwm(control, pwm_mode_));
}

void AeroShieldFirmware::sample(McuPorts& ports, CycleIo& io) {
  const FaultSet& faults = ports.faults();
  if (!faults.active(Fault::sensor_stuck)) stuck_angle_.reset();
  const double i2c_us = std::max(0.0, live_i2c_.get(faults, i2c_duration_).draw_us(ports.rng()));
  io.sensor_instant = io.t + from_us(i2c_us * config_.i2c_sample_fraction);
  io.i2c_begin = io.t;
  io.i2c_end = io.t + from_us(i2c_us);
  sample_magnet(ports, io.sensor_instant);
  const PlantSimulator& plant = ports.plant_at(io.sensor_instant);
  const double theta_true = plant.state()[0];
  const double omega_true = plant.state()[1];
  const double u_vrms = plant.inputs()[0];
  std::uint16_t angle = sensor_.read_angle();
  if (faults.active(Fault::sensor_stuck)) {
    if (!stuck_angle_) stuck_angle_ = angle;
    angle = *stuck_angle_;
  }
  if (faults.active(Fault::i2c_failure)) {
    // No ACK: Wire.requestFrom() gets no bytes and each Wire.read() returns -1, so the library's
    // (high << 8 | low) is 0xFFFF, masked to the 12-bit register width: 4095.
    angle = 0x0FFF;
  }
  double degrees = aeroshield_degrees(angle, angle_at_boot_, config_.calibration());
  // Measurement faults act on the reading the host gets (not on the calibration at boot).
  if (const ActiveFault* offset = faults.find(Fault::sensor_offset)) degrees += offset->number("deg");
  if (const ActiveFault* noise = faults.find(Fault::sensor_noise)) degrees += noise->number("sd_deg") * ports.rng().normal();
  io.t += from_us(i2c_us);
  io.t += from_us(config_.adc_us);
  const float potentiometer = static_cast<float>(AeroShieldHardware::adc_count(potentiometer_percent_)) * 100.0f / 1024.0f;

  PacketBuffer& p = *io.telemetry;
  p.set_number(f_output_, static_cast<float>(degrees));
  p.set_raw(f_control_, io.command.first(4));  // echo: the float exactly as received, NaN bits included
  p.set_number(f_pot_, potentiometer);
  io.record_values = {static_cast<double>(pwm_), u_vrms, theta_true, omega_true, static_cast<double>(angle)};
}

nlohmann::json AeroShieldFirmware::state_json() const {
  return {{"pwm", pwm_},
          {"potentiometer_percent", potentiometer_percent_},
          {"angle_at_boot", angle_at_boot_},
          {"as5600_angle", sensor_.read_angle()},
          {"as5600_raw_angle", sensor_.read_raw_angle()},
          {"as5600_status", sensor_.status()}};
}

}  // namespace hilbench
