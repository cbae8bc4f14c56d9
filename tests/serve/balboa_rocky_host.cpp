#include "balboa_rocky_host.hpp"

#include <cmath>
#include <stdexcept>

namespace hilbench::test {

BalboaRockyHost::BalboaRockyHost(const PacketLayout& telemetry, const PacketLayout& command, const RockyGains& gains)
    : telemetry_(telemetry),
      command_(command),
      f_left_(telemetry.index_of("left_counts")),
      f_right_(telemetry.index_of("right_counts")),
      f_gyro_y_(telemetry.index_of("gyro_y")),
      f_accel_x_(telemetry.index_of("accel_x")),
      f_accel_z_(telemetry.index_of("accel_z")),
      f_dt_(telemetry.index_of("dt")),
      f_cmd_left_(command.index_of("left")),
      f_cmd_right_(command.index_of("right")) {
  controller.gains = gains;
}

std::span<const std::uint8_t> BalboaRockyHost::step(std::span<const std::uint8_t> packet) {
  telemetry_.assign(packet);
  const auto field = [this](std::size_t f) { return static_cast<std::int32_t>(telemetry_.get_signed(f)); };
  const std::int32_t gyro_y = field(f_gyro_y_);
  const std::array<std::int32_t, 2> counts{field(f_left_), field(f_right_)};
  if (!calibrated()) {
    // The robot is still: the mean gyro reading is its zero, the mean accelerometer its angle.
    gyro_total_ += gyro_y;
    accel_x_ += static_cast<double>(field(f_accel_x_));
    accel_z_ += static_cast<double>(field(f_accel_z_));
    if (++calibrating_ == kCalibrationSamples) {
      gyro_zero_ = static_cast<std::int32_t>(gyro_total_ / kCalibrationSamples);
      angle_mdeg_ = static_cast<std::int32_t>(std::atan2(accel_z_, accel_x_) * 57296.0);
    }
    last_ = counts;
  } else {
    // Balance.cpp's rate in deg/s is (g.y − zero)/29; integrated here over the measured step in
    // millidegrees, so a late packet does not lose angle.
    const std::int64_t rate_mdeg_s = static_cast<std::int64_t>(gyro_y - gyro_zero_) * 1000 / 29;
    angle_mdeg_ += static_cast<std::int32_t>(rate_mdeg_s * static_cast<std::int64_t>(telemetry_.get_unsigned(f_dt_)) / 1000000);
    std::array<std::int16_t, 2> speed{};
    for (std::size_t i = 0; i < 2; ++i) {
      speed[i] = static_cast<std::int16_t>(counts[i] - last_[i]);
      last_[i] = counts[i];
      distance_[i] += speed[i];
    }
    const RockyController::Step s = controller.update({angle_mdeg_, distance_[0], distance_[1], speed[0], speed[1]});
    if (s.armed_now) {
      distance_ = {0, 0};  // balanceResetEncoders()
      ++arms;
    }
    if (s.drive) command = {s.left, s.right};
    if (controller.check_shutoff()) {
      command = {0, 0};
      ++trips;
    }
  }
  command_.set_number(f_cmd_left_, command.first);
  command_.set_number(f_cmd_right_, command.second);
  return command_.bytes();
}

}  // namespace hilbench::test
