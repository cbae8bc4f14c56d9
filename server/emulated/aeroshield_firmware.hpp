#pragma once
// The AeroShield MCU sketch (docs/reference/aeroshield-mcu.md section 2) as the MCU engine runs it: calibration and
// beeps in setup(), then per command: read 4 bytes, write the motor PWM (D5), stamp control_time, read
// the AS5600 over I²C, read the potentiometer (A3), send the 24-byte packet.
#include <cstdint>
#include <optional>
#include <string>

#include "aeroshield_hardware.hpp"
#include "command_reply_firmware.hpp"
#include "core/jitter_spec.hpp"
#include "device/firmware_kind.hpp"
#include "faults/fault_set.hpp"
#include "plant/sensors/as5600.hpp"
#include "pwm_conversion.hpp"

namespace hilbench {

// fixtures/devices/aeroshield.json, key by key (the table in aeroshield_firmware.cpp).
struct AeroShieldConfig : FirmwareConfig, AeroShieldHardware {
  // timing
  double command_read_us = 16.0;     // four Serial.read() calls and the union copy
  double actuate_us = 32.0;          // the support library's float maths and analogWrite
  double i2c_read_us = 546.3;        // AS5600 angle read at 100 kHz (seed 1.4, oscilloscope)
  double i2c_sample_fraction = 0.5;  // where in the transaction the angle is latched
  double adc_us = 112.0;             // analogRead(A3)
  double pack_us = 15.0;             // dt, the struct copy and the first Serial.write
  // boot
  double bootloader_ms = 400.0;
  double calibration_ms = 400.0;     // two 200 ms waits while ZPOS/MPOS are programmed
  int beeps = 3;
  double beep_on_ms = 200.0;
  double beep_off_ms = 200.0;
  int beep_pwm = 1;
  // actuator
  std::string pwm = "saturate";      // percent -> PWM: saturate (the seed's text) or avr (the published sketch)
};

class AeroShieldFirmware final : public CommandReplyFirmware {
 public:
  AeroShieldFirmware(const AeroShieldConfig& config, const FirmwareSetup& setup);

  [[nodiscard]] std::vector<std::string> record_columns() const override;
  [[nodiscard]] BenchNs bootloader_duration() const override;
  [[nodiscard]] BenchNs setup_duration() const override;
  [[nodiscard]] std::vector<SetupStep> setup_steps() override;
  [[nodiscard]] nlohmann::json state_json() const override;
  [[nodiscard]] std::vector<EffectiveSetting> settings() const override { return settings_; }
  [[nodiscard]] std::vector<ParameterSpec> board_inputs() const override {
    return {{"pot", "%", 0.0, 100.0, "potentiometer on A3 (read through the 10-bit ADC)"}};
  }
  void set_board_input(const std::string& name, double value) override {
    if (name == "pot") potentiometer_percent_ = value;
  }

  [[nodiscard]] double potentiometer_percent() const { return potentiometer_percent_; }
  [[nodiscard]] std::uint8_t pwm() const { return pwm_; }
  [[nodiscard]] const As5600& sensor() const { return sensor_; }

 private:
  void actuate(McuPorts& ports, BenchNs t, std::span<const std::uint8_t> command) override;
  void sample(McuPorts& ports, CycleIo& io) override;
  void on_reset(McuPorts& ports, BenchNs t) override;
  void write_pwm(McuPorts& ports, BenchNs t, std::uint8_t pwm);
  void sample_magnet(McuPorts& ports, BenchNs t);

  AeroShieldConfig config_;
  JitterSpec i2c_duration_;
  PwmMode pwm_mode_ = PwmMode::saturate;
  double potentiometer_percent_;
  std::size_t f_output_, f_control_, f_pot_;
  std::vector<EffectiveSetting> settings_;

  // Sketch state (lost at reset)
  As5600 sensor_;
  std::uint16_t angle_at_boot_ = 0;
  std::uint8_t pwm_ = 0;
  std::optional<std::uint16_t> stuck_angle_;  // the reading a sensor_stuck fault froze
  LiveSpec live_i2c_{Fault::i2c_delay};
};

}  // namespace hilbench
