#include "aeroshield_angle.hpp"

#include <cmath>

namespace hilbench {

namespace {

// round(|deg| · 4096/360) whole raw steps, as the support library rounds the range offsets.
int offset_steps(double deg) { return static_cast<int>(std::lround(std::abs(deg) * 4096.0 / 360.0)); }

void write_12bit(As5600& sensor, std::uint8_t high_address, int value) {
  const auto v = static_cast<std::uint16_t>(value & 0x0FFF);
  sensor.write_register(high_address, static_cast<std::uint8_t>(v >> 8));
  sensor.write_register(static_cast<std::uint8_t>(high_address + 1), static_cast<std::uint8_t>(v & 0xFF));
}

}  // namespace

void program_range_around(As5600& sensor, double below_deg, double above_deg) {
  const int raw = sensor.read_raw_angle();
  write_12bit(sensor, As5600::kZposHi, raw - offset_steps(below_deg));  // & 0x0FFF is mod 4096, also below 0
  write_12bit(sensor, As5600::kMposHi, raw + offset_steps(above_deg));
}

void program_range_around(As5600& sensor, const As5600RangeCalibration& calibration) {
  program_range_around(sensor, calibration.below_deg, calibration.above_deg);
}

double aeroshield_degrees_per_step(const As5600RangeCalibration& calibration) {
  const int range = offset_steps(calibration.below_deg) + offset_steps(calibration.above_deg);
  return 360.0 * range / (4096.0 * 4096.0);
}

double aeroshield_degrees(std::uint16_t angle, std::uint16_t angle_at_boot) {
  return (static_cast<double>(angle) - static_cast<double>(angle_at_boot)) * 360.0 * 3072.0 / (4096.0 * 4096.0);
}

double aeroshield_degrees(std::uint16_t angle, std::uint16_t angle_at_boot, const As5600RangeCalibration& calibration) {
  return (static_cast<double>(angle) - static_cast<double>(angle_at_boot)) * aeroshield_degrees_per_step(calibration);
}

}  // namespace hilbench
