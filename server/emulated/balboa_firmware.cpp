// The Balboa 32U4 served with the binary AeroShield-family protocol (fixtures/protocols/balboa.json).
// The report gives no host protocol; this one lets a host run the balancing loop: per command read the
// two int16 wheel speeds, setSpeeds (clamped to ±300 as the library does), stamp control_time, latch the
// encoder counters, read the LSM6 over I²C, send the packed telemetry.
#include <cstring>

#include "balboa_sensors.hpp"
#include "command_reply_firmware.hpp"
#include "core/config_error.hpp"
#include "device/config_table.hpp"
#include "device/firmware_kind.hpp"
#include "faults/fault_set.hpp"
#include "protocol/packet_codec.hpp"

namespace hilbench {

namespace {

struct BalboaConfig : FirmwareConfig {
  double command_read_us = 16.0, actuate_us = 20.0, encoder_read_us = 8.0, imu_read_us = 560.0, pack_us = 20.0;
  double bootloader_ms = 400.0, setup_ms = 100.0;
};


const ConfigTable<BalboaConfig> kBalboaTable{{
    {"timing", "command_read_us", &BalboaConfig::command_read_us, 0, kConfigMax, "us", "the two int16 Serial.read()s"},
    {"timing", "actuate_us", &BalboaConfig::actuate_us, 0, kConfigMax, "us", "setSpeeds"},
    {"timing", "encoder_read_us", &BalboaConfig::encoder_read_us, 0, kConfigMax, "us", "latching both encoder counters"},
    {"timing", "imu_read_us", &BalboaConfig::imu_read_us, 0, kConfigMax, "us", "the LSM6DS33 read over I2C (sampled in its middle)"},
    {"timing", "pack_us", &BalboaConfig::pack_us, 0, kConfigMax, "us", "dt, the struct copy and the first Serial.write"},
    {"boot", "bootloader_ms", &BalboaConfig::bootloader_ms, 0, kConfigMax, "ms", "reset -> setup()"},
    {"boot", "setup_ms", &BalboaConfig::setup_ms, 0, kConfigMax, "ms", "setup() up to Serial.begin"},
}};

class BalboaFirmware final : public CommandReplyFirmware {
 public:
  BalboaFirmware(const BalboaConfig& config, const FirmwareSetup& setup)
      : CommandReplyFirmware(setup.protocol.telemetry, {config.command_read_us, config.actuate_us, config.pack_us}), config_(config) {
    if (setup.protocol.command.size() != 4) {
      throw ConfigError(setup.protocol.file.string() + ": command: the balboa firmware reads two int16 (4 bytes)");
    }
    const PacketLayout& tl = setup.protocol.telemetry;
    for (const char* name : {"left_counts", "right_counts", "cmd_left", "cmd_right", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"}) {
      fields_.push_back(tl.index_of(name));
    }
  }

  [[nodiscard]] std::vector<std::string> record_columns() const override {
    return {"applied_u_left", "applied_u_right", "tilt_true_rad"};
  }
  [[nodiscard]] BenchNs bootloader_duration() const override { return from_ms(config_.bootloader_ms); }
  [[nodiscard]] BenchNs setup_duration() const override { return from_ms(config_.setup_ms); }
  [[nodiscard]] std::vector<SetupStep> setup_steps() override {
    // The counters read zero from setup() on, wherever the wheels are (the robot may have rolled).
    return {{0, [this](McuPorts& ports, BenchNs t) { sensors_.zero_encoders(ports.plant_at(t)); }}};
  }
  [[nodiscard]] nlohmann::json state_json() const override {
    return {{"applied_u_left", applied_[0]}, {"applied_u_right", applied_[1]}};
  }

 private:
  void on_reset(McuPorts& ports, BenchNs t) override {
    PlantSimulator& plant = ports.plant_at(t);
    sensors_.bind(plant);
    BalboaSensors::set_speeds(plant, 0, 0);  // reset: the motor driver pins go low
    applied_ = {0, 0};
  }

  void actuate(McuPorts& ports, BenchNs t, std::span<const std::uint8_t> command) override {
    std::int16_t left = 0, right = 0;
    std::memcpy(&left, command.data(), 2);  // little-endian AVR, as the host sends
    std::memcpy(&right, command.data() + 2, 2);
    PlantSimulator& plant = ports.plant_at(t);
    double scale = 1.0;
    if (const ActiveFault* weak = ports.faults().find(Fault::thrust_scale)) scale = weak->number("scale");
    const auto l = static_cast<std::int16_t>(std::clamp<int>(left, -300, 300) * scale);
    const auto r = static_cast<std::int16_t>(std::clamp<int>(right, -300, 300) * scale);
    BalboaSensors::set_speeds(plant, l, r);
    applied_ = {static_cast<double>(l), static_cast<double>(r)};
  }

  void sample(McuPorts& ports, CycleIo& io) override {
    enum { f_left, f_right, f_cmd_l, f_cmd_r, f_gx, f_gy, f_gz, f_ax, f_ay, f_az };
    const auto counts = sensors_.read_encoders(ports.plant_at(io.t + from_us(config_.encoder_read_us * 0.5)));
    io.t += from_us(config_.encoder_read_us);
    io.sensor_instant = io.t + from_us(config_.imu_read_us * 0.5);
    const PlantSimulator& plant = ports.plant_at(io.sensor_instant);
    const Lsm6Sample imu = sensors_.read_imu(plant, ports.rng());
    io.record_values = {applied_[0], applied_[1], BalboaSensors::true_tilt(plant)};
    io.t += from_us(config_.imu_read_us);

    PacketBuffer& p = *io.telemetry;
    p.set_number(fields_[f_left], counts[0]);
    p.set_number(fields_[f_right], counts[1]);
    p.set_raw(fields_[f_cmd_l], io.command.first(2));
    p.set_raw(fields_[f_cmd_r], io.command.subspan(2, 2));
    for (int i = 0; i < 3; ++i) {
      p.set_number(fields_[static_cast<std::size_t>(f_gx + i)], imu.g[static_cast<std::size_t>(i)]);
      p.set_number(fields_[static_cast<std::size_t>(f_ax + i)], imu.a[static_cast<std::size_t>(i)]);
    }
  }

  BalboaConfig config_;
  std::vector<std::size_t> fields_;
  BalboaSensors sensors_;
  std::array<double, 2> applied_{};
};

HILBENCH_REGISTRATION = FirmwareRegistry::instance().add(firmware_kind<BalboaConfig>({
    .name = "balboa",
    .summary = "the Balboa 32U4 in the AeroShield family: two int16 wheel commands in, encoder counts and LSM6DS33 registers out",
    .table = kBalboaTable,
    .faults = {Fault::thrust_scale},
    .create = [](const BalboaConfig& config, const FirmwareSetup& setup) -> std::unique_ptr<DeviceFirmware> {
      return std::make_unique<BalboaFirmware>(config, setup);
    },
}));

}  // namespace

}  // namespace hilbench
