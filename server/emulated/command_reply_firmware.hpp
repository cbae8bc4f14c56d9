#pragma once
// The loop of every AeroShield-family sketch (the AeroShield, the rotary pendulums, the Balboa over its
// binary protocol), written once as a template method: when loop() finds a whole command it
//   stamps time = micros()                       (the top of the iteration)
//   reads the command bytes                      command_read_us
//   actuates                                     actuate_us, then control_time = micros()
//   samples its sensors                          the firmware's own reads (I2C angle, encoders, IMU)
//   packs and sends the reply                    pack_us, with dt = time − the previous packet's time
// The firmware supplies the two device-specific steps (actuate, sample: the sensor is the strategy)
// and its boot; this class owns the steps' order, the common fields and the wrap-safe dt.
#include <cstdint>
#include <span>

#include "mcu/device_firmware.hpp"
#include "protocol/packet_codec.hpp"
#include "protocol/packet_layout.hpp"

namespace hilbench {

struct CommandReplyTiming {
  double command_read_us = 16.0;  // the Serial.read() calls and the copy into the command variable
  double actuate_us = 20.0;       // the sketch's maths and the output write
  double pack_us = 15.0;          // dt, the struct copy and the first Serial.write
};

class CommandReplyFirmware : public DeviceFirmware {
 public:
  void cycle(McuPorts& ports, CycleIo& io) final;
  void reset(McuPorts& ports, BenchNs t) final;

 protected:
  // `telemetry` must have the fields time, control_time and dt (u32).
  CommandReplyFirmware(const PacketLayout& telemetry, const CommandReplyTiming& timing);

  // Writes the outputs for `command` (the raw bytes, all zero for the boot packet) at MCU time t.
  virtual void actuate(McuPorts& ports, BenchNs t, std::span<const std::uint8_t> command) = 0;
  // Reads the sensors from io.t on: advances io.t by the reads' cost, sets io.sensor_instant and
  // io.record_values, and fills the telemetry fields other than time, control_time and dt.
  virtual void sample(McuPorts& ports, CycleIo& io) = 0;
  // The reset line: outputs to their reset state, the sketch's own variables lost.
  virtual void on_reset(McuPorts& ports, BenchNs t) = 0;

 private:
  CommandReplyTiming timing_;
  std::size_t f_time_, f_control_time_, f_dt_;
  std::uint32_t previous_time_ = 0;  // the last packet's time (a sketch variable: lost at reset)
};

}  // namespace hilbench
