#pragma once
// The Pololu Balboa 32U4 "Rocky" self-balancing robot of seed 002 (docs/reference/seed_002.md): the report's
// wheeled inverted pendulum driven by two first-order speed-controlled motors.
//
//   wheel i:  v̇_i = α_i (β_i u_i − v_i),  ẋ_i = v_i           (report §1.3, corrected: DC gain β, rate α)
//   body:     θ̈ = (g/l) sin θ − (a/l) cos θ − 2ζω_n θ̇ + d/J,   a = (v̇_L + v̇_R)/2
//
// The body equation is the report's linear H_vθ(s) = −(s/l)/(s² − g/l) (§1.4) written for any tilt, so
// its linearisation at upright is exactly the report's (poles ±√(g/l) = ±4.515 rad/s). θ > 0 leans in
// the direction of positive wheel travel: positive cart acceleration drives θ negative, and the
// firmware answers a positive θ with a positive speed command ("drive under the fall").
//
// u_i is the Balboa32U4Motors speed command (int16, clamped to ±300 = 75 % PWM duty). Sensors (outputs)
// are the wheel shaft angles for the quadrature encoders (12 counts per motor turn × 162.5 gear) and an
// LSM6DS33 gyro y and accelerometer x/z in register units (balboa_imu.hpp quantises and adds noise).
#include <array>
#include <cmath>

#include "../autodiff_plant.hpp"

namespace hilbench {

class BalboaSeed002Model final : public AutoDiffPlant<BalboaSeed002Model> {
 public:
  enum State : std::size_t { tilt, tilt_rate, left_pos, left_speed, right_pos, right_speed, state_count };
  enum Input : std::size_t { left_cmd, right_cmd, input_count };
  enum Param : std::size_t {
    gravity,
    length,
    damping_ratio,
    alpha_left,
    alpha_right,
    beta_left,
    beta_right,
    command_limit,
    wheel_diameter,
    gear_ratio,
    motor_counts_per_turn,
    imu_mount_offset,
    gyro_mdps_per_lsb,
    accel_mg_per_lsb,
    gyro_bias_dps,
    accel_bias_x_mg,
    accel_bias_z_mg,
    gyro_noise_dps,
    accel_noise_mg,
    body_inertia,
    param_count
  };
  enum Output : std::size_t {
    out_tilt,
    out_tilt_rate,
    out_left_wheel,
    out_right_wheel,
    out_left_speed,
    out_right_speed,
    out_cart_accel,
    out_gyro_y,
    out_accel_x,
    out_accel_z,
    output_count
  };

  BalboaSeed002Model();

  [[nodiscard]] std::string model_name() const override { return "balboa-seed002"; }
  [[nodiscard]] std::span<const SignalSpec> state_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> input_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> disturbance_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> output_specs() const override;
  [[nodiscard]] std::span<const ParameterSpec> parameter_specs() const override;
  [[nodiscard]] ParameterSet& parameters() override { return params_; }
  [[nodiscard]] const ParameterSet& parameters() const override { return params_; }
  void condition_inputs(std::span<double> u) const override;
  void outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const override;
  [[nodiscard]] std::optional<TapTarget> tap_target() const override;
  [[nodiscard]] std::vector<OperatingPoint> operating_points() const override;
  [[nodiscard]] double mechanical_energy(std::span<const double> x) const override;

  [[nodiscard]] double wheel_radius() const { return 0.5 * params_[wheel_diameter]; }
  [[nodiscard]] double counts_per_wheel_turn() const { return params_[motor_counts_per_turn] * params_[gear_ratio]; }

  template <class S>
  void rhs(const EvalContext& ctx, const S* x, S* xdot) const {
    const ParameterSet& p = params_;
    const S left_accel = p[alpha_left] * (p[beta_left] * ctx.u[left_cmd] - x[left_speed]);
    const S right_accel = p[alpha_right] * (p[beta_right] * ctx.u[right_cmd] - x[right_speed]);
    const S cart_accel = 0.5 * (left_accel + right_accel);
    const double l = p[length];
    const double omega_n = std::sqrt(p[gravity] / l);
    using std::cos, std::sin;
    xdot[tilt] = x[tilt_rate];
    xdot[tilt_rate] = (p[gravity] / l) * sin(x[tilt]) - (cart_accel / l) * cos(x[tilt]) -
                      2.0 * p[damping_ratio] * omega_n * x[tilt_rate] + ctx.d[0] / p[body_inertia];
    xdot[left_pos] = x[left_speed];
    xdot[left_speed] = left_accel;
    xdot[right_pos] = x[right_speed];
    xdot[right_speed] = right_accel;
  }

 private:
  ParameterSet params_;
};

}  // namespace hilbench
