#pragma once
// A motor-and-quadrature-encoder rig's MCU (the rotary pendulums of seeds 000, 001 and 004): per command
// read the 4-byte float, write the actuator, stamp control_time, latch the encoder counters, send the
// packed telemetry. None of those reports gives a host protocol; this is the AeroShield family's
// (docs/reference/aeroshield-mcu.md section 1) with encoder counts in place of the angle, so the same host code works.
// Which plant input the command drives and which plant outputs the counters follow is data: the
// device file (fixtures/devices/furuta.json) names them, so a new rig of this kind is a fixture, not code.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "command_reply_firmware.hpp"
#include "device/firmware_kind.hpp"
#include "plant/models/furuta_encoder.hpp"

namespace hilbench {

struct EncoderChannel {
  std::string field;        // telemetry field (i32)
  std::string output;       // plant output it follows (rad)
  double counts_per_turn = 0;       // edges per turn after ×4 decoding, or...
  std::string counts_per_turn_param;  // ...the plant parameter that holds it
  int direction = 1;
  // Resolved at reset against the plant:
  std::size_t output_index = 0;
  std::size_t field_index = 0;
  QuadratureEncoder encoder;
};

// fixtures/devices/furuta.json, key by key (the table in encoder_motor_firmware.cpp).
struct EncoderMotorConfig : FirmwareConfig {
  double command_read_us = 16.0;
  double actuate_us = 20.0;
  double encoder_read_us = 8.0;  // reading two 32-bit counters with interrupts off
  double pack_us = 15.0;
  double bootloader_ms = 400.0;
  double setup_ms = 100.0;
  std::string input;             // plant input the command drives (required)
  double command_scale = 1.0;    // plant input per command unit
  double command_limit = 0.0;    // |command| clamp in the firmware; 0 = none
  std::vector<EncoderChannel> encoders;  // (required, at least one)
};

class EncoderMotorFirmware final : public CommandReplyFirmware {
 public:
  EncoderMotorFirmware(const EncoderMotorConfig& config, const FirmwareSetup& setup);

  [[nodiscard]] std::vector<std::string> record_columns() const override;
  [[nodiscard]] BenchNs bootloader_duration() const override;
  [[nodiscard]] BenchNs setup_duration() const override;
  [[nodiscard]] std::vector<SetupStep> setup_steps() override;
  [[nodiscard]] nlohmann::json state_json() const override;

 private:
  void actuate(McuPorts& ports, BenchNs t, std::span<const std::uint8_t> command) override;
  void sample(McuPorts& ports, CycleIo& io) override;
  void on_reset(McuPorts& ports, BenchNs t) override;
  void write_actuator(McuPorts& ports, BenchNs t, double command);
  void zero_counters(McuPorts& ports, BenchNs t);

  EncoderMotorConfig config_;
  std::vector<EncoderChannel> channels_;
  std::size_t f_control_;

  // Sketch state (lost at reset)
  std::optional<std::size_t> input_index_;
  double applied_ = 0.0;
  std::vector<std::int32_t> last_counts_, stuck_counts_;
  bool stuck_ = false;
};

}  // namespace hilbench
