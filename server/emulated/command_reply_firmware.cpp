#include "command_reply_firmware.hpp"

namespace hilbench {

CommandReplyFirmware::CommandReplyFirmware(const PacketLayout& telemetry, const CommandReplyTiming& timing)
    : timing_(timing),
      f_time_(telemetry.index_of("time")),
      f_control_time_(telemetry.index_of("control_time")),
      f_dt_(telemetry.index_of("dt")) {}

void CommandReplyFirmware::reset(McuPorts& ports, BenchNs t) {
  on_reset(ports, t);
  previous_time_ = 0;
}

void CommandReplyFirmware::cycle(McuPorts& ports, CycleIo& io) {
  const std::uint32_t time = ports.micros(io.t);
  if (!io.boot_packet) io.t += from_us(timing_.command_read_us);
  io.t += from_us(timing_.actuate_us);
  actuate(ports, io.t, io.command);
  const std::uint32_t control_time = ports.micros(io.t);
  sample(ports, io);
  const std::uint32_t dt = io.boot_packet ? 0u : time - previous_time_;  // unsigned: survives the wrap
  io.t += from_us(timing_.pack_us);

  PacketBuffer& p = *io.telemetry;
  p.set_unsigned(f_time_, time);
  p.set_unsigned(f_control_time_, control_time);
  p.set_unsigned(f_dt_, dt);
  previous_time_ = time;
}

}  // namespace hilbench
