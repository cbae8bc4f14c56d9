#pragma once
// What one device's MCU firmware does, in the terms the MCU engine schedules: the sketch's setup() steps
// after reset, and one main-loop iteration that found a complete command. The engine owns time, the
// UART model and the boot sequence common to every Arduino-style device; a firmware file owns the
// device-specific behaviour (actuator mapping, sensor reads, telemetry fields) and its timing costs.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bench_time.hpp"
#include "core/effective_setting.hpp"
#include "core/random_source.hpp"
#include "plant/plant_simulator.hpp"

namespace hilbench {

class FaultSet;
class PacketBuffer;
struct ProtocolSpec;

// The MCU's view of the world at a given instant: the plant it is wired to, its micros() clock and the
// device's seeded random source.
class McuPorts {
 public:
  virtual ~McuPorts() = default;
  // Advances the plant to t (never backwards) and returns it, so reads and writes happen at t.
  virtual PlantSimulator& plant_at(BenchNs t) = 0;
  [[nodiscard]] virtual std::uint32_t micros(BenchNs t) const = 0;
  virtual RandomSource& rng() = 0;
  // The faults currently injected (sensor, actuator and timing faults act inside the firmware path).
  [[nodiscard]] virtual const FaultSet& faults() const = 0;
  // Serial.write/print from the sketch's own loop at MCU time t (a tick's text line). Returns when the
  // call returns: later than t when the TX buffer was full (the sketch blocks, as HardwareSerial does).
  virtual BenchNs serial_write(std::span<const std::uint8_t> bytes, BenchNs t) = 0;
};

// One loop iteration that found a command: the firmware advances `t` by each step's cost, fills the
// telemetry packet and the values of its record columns.
struct CycleIo {
  BenchNs t = 0;                                   // firmware time cursor; starts at the top of loop()
  std::span<const std::uint8_t> command;           // the raw command bytes (all zero for the boot packet)
  bool boot_packet = false;
  PacketBuffer* telemetry = nullptr;
  std::vector<double> record_values;               // one per record_columns()
  BenchNs sensor_instant = 0;                      // when the sensor sampled the plant (for the record)
  BenchNs i2c_begin = 0, i2c_end = 0;              // the sensor's I²C read, START to STOP (--vcd); equal: none
};

struct SetupStep {
  BenchNs at = 0;  // offset from the start of setup() (after the bootloader), before boot-time scaling
  std::function<void(McuPorts&, BenchNs)> run;
};

class DeviceFirmware {
 public:
  virtual ~DeviceFirmware() = default;

  // Extra record columns (e.g. "pwm", "theta_true_rad"), in the order of CycleIo::record_values.
  [[nodiscard]] virtual std::vector<std::string> record_columns() const = 0;
  // Nominal durations (before --boot-ms scaling): bootloader, and setup() up to Serial.begin.
  [[nodiscard]] virtual BenchNs bootloader_duration() const = 0;
  [[nodiscard]] virtual BenchNs setup_duration() const = 0;
  [[nodiscard]] virtual std::vector<SetupStep> setup_steps() = 0;
  // Reset line asserted: outputs go to their reset state (motor off), sketch variables are lost.
  virtual void reset(McuPorts& ports, BenchNs t) = 0;
  // One loop() iteration that found a command (or the unsolicited packet at the end of setup()).
  virtual void cycle(McuPorts& ports, CycleIo& io) = 0;
  // Inputs a person can change on the board (the potentiometer knob), with their ranges.
  [[nodiscard]] virtual std::vector<ParameterSpec> board_inputs() const { return {}; }
  virtual void set_board_input(const std::string& name, double value) { (void)name, (void)value; }
  // Extra firmware-specific state for diagnostics (control channel, record).
  [[nodiscard]] virtual nlohmann::json state_json() const { return nlohmann::json::object(); }
  // The user-overridable settings in effect (i2c_read_us, pwm, ...) with where each came from.
  [[nodiscard]] virtual std::vector<EffectiveSetting> settings() const { return {}; }

  // Whether setup() ends with one unsolicited telemetry packet (the AeroShield family does).
  [[nodiscard]] virtual bool sends_boot_packet() const { return true; }
  // Whether a host opening the port resets the MCU (an Uno's DTR auto-reset; a native-USB 32U4 does not).
  [[nodiscard]] virtual bool resets_on_host_open() const { return true; }

  // A loop() with timed work of its own (a control loop on millis(), periodic prints) rather than only
  // work triggered by a command. After Serial.begin the engine asks for the first wake-up; at each one it
  // calls tick(), which does that iteration's work (plant reads and writes, ports.serial_write) and
  // returns the next wake-up. std::nullopt: no timed work until the next reset. Ticks and command cycles
  // share one time line; in lockstep, ticks run up to the latest host byte's arrival (a command-less
  // device is advanced by one period per byte the host writes).
  [[nodiscard]] virtual std::optional<BenchNs> first_tick(McuPorts& ports, BenchNs serial_begin) {
    (void)ports, (void)serial_begin;
    return std::nullopt;
  }
  virtual std::optional<BenchNs> tick(McuPorts& ports, BenchNs t) {
    (void)ports, (void)t;
    return std::nullopt;
  }
};

}  // namespace hilbench
