#include "balboa_rocky_host.hpp"

namespace hilbench::test {

BalboaPacketHost::BalboaPacketHost(const PacketLayout& telemetry, const PacketLayout& command, const controllers::RockyGains& gains)
    : rocky(gains),
      telemetry_(telemetry),
      command_(command),
      f_left_(telemetry.index_of("left_counts")),
      f_right_(telemetry.index_of("right_counts")),
      f_gyro_y_(telemetry.index_of("gyro_y")),
      f_accel_x_(telemetry.index_of("accel_x")),
      f_accel_z_(telemetry.index_of("accel_z")),
      f_dt_(telemetry.index_of("dt")),
      f_cmd_left_(command.index_of("left")),
      f_cmd_right_(command.index_of("right")) {}

std::span<const std::uint8_t> BalboaPacketHost::step(std::span<const std::uint8_t> packet) {
  telemetry_.assign(packet);
  const auto field = [this](std::size_t f) { return static_cast<std::int32_t>(telemetry_.get_signed(f)); };
  const auto [left, right] = rocky.step({field(f_left_), field(f_right_), field(f_gyro_y_), field(f_accel_x_), field(f_accel_z_),
                                         static_cast<std::uint32_t>(telemetry_.get_unsigned(f_dt_))});
  command_.set_number(f_cmd_left_, left);
  command_.set_number(f_cmd_right_, right);
  return command_.bytes();
}

}  // namespace hilbench::test
