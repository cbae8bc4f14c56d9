#pragma once
// The settings a user changes on a device from outside its files: serve's flags, a scenario, a lab seat.
// A value the device's files own is optional here: absent means "the file's", so no command-line default
// can shadow the file (serve once ignored the device file's I2C read time that way). Which of these a
// device takes is declared (its firmware's FirmwareKind::options and the engine's own); the device builder
// refuses an option given for a device that does not have it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/effective_setting.hpp"

namespace hilbench {

// The bench's two clocks: the wall (real time), or simulated time paced by the host (lockstep).
enum class ClockMode { real, lockstep };

// The overridable settings a firmware or the engine may declare.
enum class DeviceOption {
  i2c_read_us,    // the angle sensor's I2C read duration (AeroShield: AS5600)
  i2c_jitter,     // its distribution
  pwm,            // percent -> PWM conversion (saturate | avr)
  loop_jitter,    // delay from a command's last byte to loop() noticing it (devices that read commands)
  reset_on_open,  // --no-reset-on-open (devices whose host open resets the MCU)
};

struct DeviceOptionInfo {
  DeviceOption option;
  const char* name;  // as in files and messages: "i2c_read_us"
  const char* flag;  // the command line's: "--i2c-us"
  const char* meaning;
};

[[nodiscard]] const std::vector<DeviceOptionInfo>& device_option_catalogue();
[[nodiscard]] const DeviceOptionInfo& device_option_info(DeviceOption option);

struct DeviceOptions {
  std::uint64_t seed = 1;            // every random draw of the device (jitter, sensor noise, faults)
  double boot_ms = 2000.0;           // reset -> banner; the firmware's nominal timeline is scaled to it
  std::uint32_t micros_start_us = 0; // micros() when setup() starts (test the 32-bit wrap)
  double lockstep_ts_s = 0.0;        // > 0: lockstep, the host sends a command every ts seconds
  std::optional<long> baud;          // the device's line speed; absent: the protocol file's
  bool baud_auto = false;            // follow the host's line speed (the transport reports it)
  std::optional<bool> reset_on_open; // absent: the firmware's (an Uno resets on open, a 32U4 does not)
  std::optional<double> i2c_read_us;
  std::optional<std::string> i2c_jitter;   // SPEC
  std::optional<std::string> loop_jitter;  // SPEC
  std::optional<std::string> pwm;          // saturate | avr
  std::vector<std::string> faults;         // active from power-on: NAME:KEY=VALUE,...
  nlohmann::json integrator = nlohmann::json::object();  // keys of the plant file's "integrator" to replace

  // The options of the enum that are set (for the builder's "does this device take it" check).
  [[nodiscard]] std::vector<DeviceOption> given() const;
};

}  // namespace hilbench
