#include "balboa_seed002_model.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

#include "../plant_registry.hpp"

namespace hilbench {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double kStandardGravity = 9.80665;  // the accelerometer's "g" (its datasheet unit)
using Model = BalboaSeed002Model;

const std::array<SignalSpec, Model::state_count> kStates{{
    {"tilt_rad", "rad", "body tilt from the balance vertical, positive towards positive wheel travel"},
    {"tilt_rate_rad_s", "rad/s", "body tilt rate"},
    {"left_pos_m", "m", "left wheel ground travel"},
    {"left_speed_m_s", "m/s", "left wheel ground speed"},
    {"right_pos_m", "m", "right wheel ground travel"},
    {"right_speed_m_s", "m/s", "right wheel ground speed"},
}};
const std::array<SignalSpec, Model::input_count> kInputs{{
    {"u_left", "cmd", "left motor speed command (Balboa32U4Motors::setSpeeds, clamped to +-command_limit)"},
    {"u_right", "cmd", "right motor speed command"},
}};
const std::array<SignalSpec, 1> kDisturbances{{{"tilt_torque_nm", "N m", "external torque on the body about the axle (a push)"}}};
const std::array<SignalSpec, Model::output_count> kOutputs{{
    {"tilt_rad", "rad", "true body tilt"},
    {"tilt_rate_rad_s", "rad/s", "true body tilt rate"},
    {"left_wheel_rad", "rad", "left wheel shaft angle (encoder: motor_counts_per_turn x gear_ratio per turn)"},
    {"right_wheel_rad", "rad", "right wheel shaft angle"},
    {"left_speed_m_s", "m/s", "left wheel ground speed"},
    {"right_speed_m_s", "m/s", "right wheel ground speed"},
    {"cart_accel_m_s2", "m/s^2", "mean wheel acceleration"},
    {"gyro_y_lsb", "LSB", "LSM6 gyro y register before rounding and noise (bias included)"},
    {"accel_x_lsb", "LSB", "LSM6 accelerometer x register (body axis, up when the IMU is level) before rounding"},
    {"accel_z_lsb", "LSB", "LSM6 accelerometer z register before rounding"},
}};

// Defaults are the report's values (docs/reference/seed_002.md §2, §10); the preset lists them all.
const std::array<ParameterSpec, Model::param_count> kParams{{
    {"gravity_m_s2", "m/s^2", 0.0, inf, "gravitational acceleration (the report's 9.81)"},
    {"pendulum_length_m", "m", 1e-3, inf, "effective pendulum length l = g/omega_n^2 (Table 1)"},
    {"damping_ratio", "", 0.0, 10.0, "tilt damping ratio; the report's model is undamped (0), the hanging swing gave 0.030"},
    {"alpha_left_1_s", "1/s", 1e-3, inf, "left motor rate constant alpha (Fig. 4a)"},
    {"alpha_right_1_s", "1/s", 1e-3, inf, "right motor rate constant alpha (Fig. 4b)"},
    {"beta_left_m_s_per_cmd", "(m/s)/cmd", 0.0, inf, "left motor steady-state gain beta"},
    {"beta_right_m_s_per_cmd", "(m/s)/cmd", 0.0, inf, "right motor steady-state gain beta"},
    {"command_limit", "cmd", 0.0, 400.0, "speed command clamp of Balboa32U4Motors (300; 400 in turbo mode)"},
    {"wheel_diameter_m", "m", 1e-3, inf, "wheel diameter"},
    {"gear_ratio", "", 1.0, inf, "motor turns per wheel turn (G_RATIO)"},
    {"motor_counts_per_turn", "counts", 1.0, inf, "encoder counts per motor turn after decoding"},
    {"imu_mount_offset_rad", "rad", -3.2, 3.2, "IMU angle at the balance point (FIXED_ANGLE_CORRECTION)"},
    {"gyro_mdps_per_lsb", "mdps/LSB", 1e-3, inf, "LSM6DS33 gyro sensitivity (35 at +-1000 dps)"},
    {"accel_mg_per_lsb", "mg/LSB", 1e-4, inf, "LSM6DS33 accelerometer sensitivity (0.061 at +-2 g)"},
    {"gyro_bias_dps", "dps", -100.0, 100.0, "gyro y zero-rate offset"},
    {"accel_bias_x_mg", "mg", -1000.0, 1000.0, "accelerometer x offset"},
    {"accel_bias_z_mg", "mg", -1000.0, 1000.0, "accelerometer z offset"},
    {"gyro_noise_dps", "dps", 0.0, 100.0, "gyro white noise per sample (SD; drawn by the firmware from --seed)"},
    {"accel_noise_mg", "mg", 0.0, 1000.0, "accelerometer white noise per sample (SD)"},
    {"body_inertia_kg_m2", "kg m^2", 1e-6, inf, "estimate (not identified): turns a push torque into tilt acceleration"},
}};

HILBENCH_REGISTRATION = register_plant_model<BalboaSeed002Model>(
    "balboa-seed002", "Pololu Balboa 'Rocky' self-balancing robot (seed 002): wheeled inverted pendulum, first-order motors, LSM6 IMU");

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

BalboaSeed002Model::BalboaSeed002Model() : params_(kParams) {}

std::span<const SignalSpec> BalboaSeed002Model::state_specs() const { return kStates; }
std::span<const SignalSpec> BalboaSeed002Model::input_specs() const { return kInputs; }
std::span<const SignalSpec> BalboaSeed002Model::disturbance_specs() const { return kDisturbances; }
std::span<const SignalSpec> BalboaSeed002Model::output_specs() const { return kOutputs; }
std::span<const ParameterSpec> BalboaSeed002Model::parameter_specs() const { return kParams; }

void BalboaSeed002Model::condition_inputs(std::span<double> u) const {
  // setSpeeds takes int16 and clamps |speed| to 300 before it becomes a PWM duty of speed/400.
  const double limit = params_[command_limit];
  for (double& v : u) v = std::clamp(std::trunc(finite_or_zero(v)), -limit, limit);
}

void BalboaSeed002Model::outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const {
  const ParameterSet& p = params_;
  std::array<double, state_count> xdot{};
  rhs<double>(ctx, x.data(), xdot.data());
  const double cart_accel = 0.5 * (xdot[left_speed] + xdot[right_speed]);
  const double r = wheel_radius();
  y[out_tilt] = x[tilt];
  y[out_tilt_rate] = x[tilt_rate];
  y[out_left_wheel] = x[left_pos] / r;
  y[out_right_wheel] = x[right_pos] / r;
  y[out_left_speed] = x[left_speed];
  y[out_right_speed] = x[right_speed];
  y[out_cart_accel] = cart_accel;
  // The IMU frame is the body turned by the mounting offset: phi = 0 when its x axis is vertical. Its
  // specific force is gravity's reaction plus the cart's acceleration (world X forward, Z up), so at
  // rest atan2(a_z, a_x) = phi, as the Balboa library's lyingDown() assumes.
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const double phi = x[tilt] + p[imu_mount_offset];
  const double g = p[gravity];
  const double fx = cart_accel * std::sin(phi) + g * std::cos(phi);
  const double fz = -cart_accel * std::cos(phi) + g * std::sin(phi);
  const double mg_per_m_s2 = 1000.0 / kStandardGravity;
  y[out_gyro_y] = (x[tilt_rate] * kDeg + p[gyro_bias_dps]) * 1000.0 / p[gyro_mdps_per_lsb];
  y[out_accel_x] = (fx * mg_per_m_s2 + p[accel_bias_x_mg]) / p[accel_mg_per_lsb];
  y[out_accel_z] = (fz * mg_per_m_s2 + p[accel_bias_z_mg]) / p[accel_mg_per_lsb];
}

std::optional<TapTarget> BalboaSeed002Model::tap_target() const {
  return TapTarget{tilt, tilt_rate, params_[body_inertia]};
}

std::vector<OperatingPoint> BalboaSeed002Model::operating_points() const {
  return {{"upright", "balanced upright at rest (tilt 0), wheels still, no command",
           std::vector<double>(state_count, 0.0), {0.0, 0.0}, {0.0}, {}}};
}

double BalboaSeed002Model::mechanical_energy(std::span<const double> x) const {
  (void)x;
  return std::numeric_limits<double>::quiet_NaN();  // the report identifies no masses
}

}  // namespace hilbench
