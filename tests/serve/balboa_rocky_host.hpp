#pragma once
// The Balboa report's balancing loop run on the host over the binary protocol (fixtures/protocols/
// balboa.json), decoded by field name: the sensor side of Pololu's Balance.cpp that the report's sketch
// builds on (gyro y zero from 100 still samples, angle seeded from the accelerometer, then integrated
// from the gyro; per-update encoder deltas and distances), feeding the sketch's own controller
// (server/devices/balboa_rocky_controller.hpp: angle pre-processing with the del_theta drift filter, the
// 0.3 s start dwell, the five-term law, the left/right sync, the ±300 clip, the 0.78 rad shutoff).
#include <array>
#include <cstdint>
#include <span>
#include <utility>

#include "devices/balboa_rocky_controller.hpp"
#include "protocol/packet_codec.hpp"

namespace hilbench::test {

class BalboaRockyHost {
 public:
  BalboaRockyHost(const PacketLayout& telemetry, const PacketLayout& command, const RockyGains& gains);

  // One 10 ms update from the latest telemetry packet; returns the command packet's bytes.
  std::span<const std::uint8_t> step(std::span<const std::uint8_t> packet);
  [[nodiscard]] bool calibrated() const { return calibrating_ >= kCalibrationSamples; }

  RockyController controller;
  int arms = 0, trips = 0;
  std::pair<std::int16_t, std::int16_t> command{0, 0};

 private:
  static constexpr int kCalibrationSamples = 100;
  PacketBuffer telemetry_, command_;
  std::size_t f_left_, f_right_, f_gyro_y_, f_accel_x_, f_accel_z_, f_dt_, f_cmd_left_, f_cmd_right_;
  int calibrating_ = 0;
  std::int64_t gyro_total_ = 0;
  double accel_x_ = 0, accel_z_ = 0;
  std::int32_t gyro_zero_ = 0, angle_mdeg_ = 0;
  std::array<std::int32_t, 2> last_{}, distance_{};
};

}  // namespace hilbench::test
