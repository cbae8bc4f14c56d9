#pragma once
// The AeroShield board around its Uno (docs/reference/aeroshield-mcu.md sections 3 and 4), one model for both benches:
// the protocol-level firmware emulation (aeroshield_firmware) and the simavr board that runs the real
// sketch (simavr/aeroshield_board). Both read these numbers from the same device file
// (fixtures/devices/aeroshield.json) and convert through the same functions, so the two wire the same
// board: the motor driver's RMS voltage for a PWM duty, the magnet's mounting on the pendulum, the
// AS5600's programmed range, the potentiometer's ADC count.
#include <cstdint>

#include "plant/sensors/aeroshield_angle.hpp"
#include "plant/sensors/as5600.hpp"

namespace hilbench {

struct AeroShieldHardware {
  double magnet_rest_deg = 137.0;       // where the magnet points with the pendulum hanging (its mounting)
  double range_below_deg = 60.0;        // the AS5600 output range the support library programs at boot,
  double range_above_deg = 210.0;       //   under and over the resting angle
  double full_scale_vrms = 3.7;         // the support library's U = full_scale · sqrt(PWM / 255)
  double potentiometer_percent = 50.0;  // the knob's position at power-on

  // The motor voltage for a PWM duty; a weak motor (`thrust_scale`) gives that fraction of the thrust,
  // and thrust goes with the voltage squared.
  [[nodiscard]] double motor_vrms(std::uint8_t pwm, double thrust_scale = 1.0) const;
  // The magnet angle the AS5600 sees with the pendulum at theta (rad from its resting angle).
  [[nodiscard]] double magnet_angle_rad(double theta_rad) const;
  [[nodiscard]] As5600RangeCalibration calibration() const { return {range_below_deg, range_above_deg}; }
  // The 10-bit count of analogRead(A3) for the knob at `percent` (5 V reference): floor(p/100 · 1024), at most 1023.
  [[nodiscard]] static std::uint16_t adc_count(double percent);
};

}  // namespace hilbench
