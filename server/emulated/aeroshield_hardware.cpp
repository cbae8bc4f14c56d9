#include "aeroshield_hardware.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hilbench {

double AeroShieldHardware::motor_vrms(std::uint8_t pwm, double thrust_scale) const {
  // Mean-value model of the 976 Hz Timer0 PWM on D5 (far above the plant's poles).
  return full_scale_vrms * std::sqrt(static_cast<double>(pwm) / 255.0 * thrust_scale);
}

double AeroShieldHardware::magnet_angle_rad(double theta_rad) const {
  return magnet_rest_deg * (std::numbers::pi / 180.0) + theta_rad;
}

std::uint16_t AeroShieldHardware::adc_count(double percent) {
  const double counts = std::floor(percent / 100.0 * 1024.0);
  return static_cast<std::uint16_t>(std::clamp(counts, 0.0, 1023.0));
}

}  // namespace hilbench
