#include "furuta_seed001_model.hpp"
#include "furuta_stick_slip.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "../plant_registry.hpp"

namespace hilbench {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
using Model = FurutaSeed001Model;

// Signal names as furuta-seed000: the furuta protocol's firmware reads v_cmd and the two angle outputs.
const std::array<SignalSpec, Model::state_count> kStates{{
    {"theta_rad", "rad", "arm angle, positive counter-clockwise seen from above"},
    {"theta_dot_rad_s", "rad/s", "arm angular velocity"},
    {"alpha_rad", "rad", "pendulum angle, 0 upright, pi hanging, positive clockwise looking towards the motor"},
    {"alpha_dot_rad_s", "rad/s", "pendulum angular velocity"},
}};
const std::array<SignalSpec, 1> kInputs{{{"v_cmd", "V", "reference voltage to the current amplifier (clamped to +-command_limit_v)"}}};
const std::array<SignalSpec, Model::disturbance_count> kDisturbances{{
    {"arm_torque_nm", "N m", "external torque on the arm (acts like motor torque: the report's LQR input T)"},
    {"pendulum_torque_nm", "N m", "external torque on the pendulum joint"},
}};
const std::array<SignalSpec, 6> kOutputs{{
    {"theta_rad", "rad", "arm encoder shaft angle (quantise with theta_counts_per_turn)"},
    {"alpha_rad", "rad", "pendulum encoder shaft angle (quantise with alpha_counts_per_turn)"},
    {"motor_current_a", "A", "motor current delivered by the amplifier"},
    {"motor_torque_nm", "N m", "motor torque Kt*I"},
    {"arm_mode", "", "arm friction mode: 1 slipping forward, -1 reverse, 0 stuck"},
    {"pendulum_mode", "", "pendulum friction mode: 1 slipping forward, -1 reverse, 0 stuck"},
}};
const std::array<GuardSpec, Model::guard_count> kGuards{{
    {"arm_stop", -1},
    {"arm_break_forward", -1},
    {"arm_break_reverse", -1},
    {"pendulum_stop", -1},
    {"pendulum_break_forward", -1},
    {"pendulum_break_reverse", -1},
}};

// Defaults are Table 2 of the report (docs/reference/seed_001.md §2.1); the presets list every value.
const std::array<ParameterSpec, Model::param_count> kParams{{
    {"arm_inertia_kg_m2", "kg m^2", 0.0, inf, "horizontal arm assembly about the motor axis, I_1,Oz"},
    {"arm_mass_kg", "kg", 0.0, inf, "arm mass M_1 (enters only as M_1 L_11^2)"},
    {"arm_com_m", "m", -inf, inf, "motor axis to the arm's centre of mass, L_11"},
    {"motor_inertia_kg_m2", "kg m^2", 0.0, inf, "rotor inertia J_m, turning with the arm (direct drive)"},
    {"pendulum_mass_kg", "kg", 1e-6, inf, "pendulum mass M_2"},
    {"arm_length_m", "m", 0.0, inf, "motor axis to the pendulum pivot, L_1"},
    {"pendulum_com_m", "m", 0.0, inf, "pendulum pivot to its centre of mass, L_21"},
    {"pendulum_swing_inertia_kg_m2", "kg m^2", 0.0, inf, "pendulum inertia at its COM about the swing axis (along the arm; table I_2,B_X)"},
    {"pendulum_transverse_inertia_kg_m2", "kg m^2", 0.0, inf, "pendulum inertia at its COM perpendicular to rod and arm (table I_2,B_Y)"},
    {"pendulum_rod_inertia_kg_m2", "kg m^2", 0.0, inf, "pendulum inertia at its COM about the rod (table I_2,B_Z)"},
    {"pendulum_product_inertia_kg_m2", "kg m^2", -inf, inf, "pendulum product of inertia I_2,B_XY (C2 = M_2 L_1 L_21 - I_xy)"},
    {"gravity_m_s2", "m/s^2", 0.0, inf, "gravitational acceleration"},
    {"arm_viscous", "N m s/rad", 0.0, inf, "arm viscous damping B_theta"},
    {"arm_coulomb_nm", "N m", 0.0, inf, "arm Coulomb friction T_f,theta"},
    {"pendulum_viscous", "N m s/rad", 0.0, inf, "pendulum viscous damping B_alpha"},
    {"pendulum_coulomb_nm", "N m", 0.0, inf, "pendulum Coulomb friction T_f,alpha"},
    {"static_ratio", "", 1.0, inf, "break-away (stiction) torque / Coulomb torque, both joints"},
    {"driver_gain_a_per_v", "A/V", 0.0, inf, "current amplifier transconductance K_a (not given by the report)"},
    {"torque_constant_nm_per_a", "N m/A", 0.0, inf, "motor torque constant K_t"},
    {"command_limit_v", "V", 0.0, inf, "reference voltage saturation (not given by the report)"},
    {"current_limit_a", "A", 0.0, inf, "amplifier current limit (not given by the report)"},
    {"theta_counts_per_turn", "counts", 1.0, inf, "arm encoder counts per turn after quadrature decoding"},
    {"alpha_counts_per_turn", "counts", 1.0, inf, "pendulum encoder counts per turn after quadrature decoding"},
}};

HILBENCH_REGISTRATION = register_plant_model<FurutaSeed001Model>(
    "furuta-seed001", "ME552 rotary (Furuta) pendulum (seed 001): two-link model, stick-slip friction, current amplifier");

constexpr std::size_t speed_state(Model::Joint joint) {
  return joint == Model::arm_joint ? Model::theta_dot : Model::alpha_dot;
}

constexpr furuta_stick_slip::SpeedStates kSpeedStates{Model::theta_dot, Model::alpha_dot};
static_assert(Model::guard_count == furuta_stick_slip::kGuardCount && Model::pendulum_stop == furuta_stick_slip::kGuardsPerJoint);

}  // namespace

FurutaSeed001Model::FurutaSeed001Model() : params_(kParams) {}

std::span<const SignalSpec> FurutaSeed001Model::state_specs() const { return kStates; }
std::span<const SignalSpec> FurutaSeed001Model::input_specs() const { return kInputs; }
std::span<const SignalSpec> FurutaSeed001Model::disturbance_specs() const { return kDisturbances; }
std::span<const SignalSpec> FurutaSeed001Model::output_specs() const { return kOutputs; }
std::span<const ParameterSpec> FurutaSeed001Model::parameter_specs() const { return kParams; }
std::span<const GuardSpec> FurutaSeed001Model::guard_specs() const { return kGuards; }

void FurutaSeed001Model::parameters_changed() {
  const ParameterSet& p = params_;
  // furuta_dynamics.hpp in seed 000's axis names: I2xx = rod axis, I2yy = transverse, I2zz = swing axis.
  const double arm_about_axis = p[arm_inertia] + p[arm_mass] * p[arm_com] * p[arm_com] + p[motor_inertia];
  inertia_ = {arm_about_axis,          p[pendulum_mass],        p[arm_length],
              p[pendulum_com],         p[pendulum_rod_inertia], p[pendulum_transverse_inertia],
              p[pendulum_swing_inertia], p[pendulum_product_inertia], p[gravity]};
  friction_[arm_joint] = {p[arm_coulomb], p[arm_coulomb], p[arm_viscous], p[arm_viscous], p[static_ratio]};
  friction_[pendulum_joint] = {p[pendulum_coulomb], p[pendulum_coulomb], p[pendulum_viscous], p[pendulum_viscous],
                               p[static_ratio]};
}

void FurutaSeed001Model::condition_inputs(std::span<double> u) const {
  const double limit = params_[command_limit];
  u[0] = std::isfinite(u[0]) ? std::clamp(u[0], -limit, limit) : 0.0;
}

double FurutaSeed001Model::motor_current(double v_cmd) const {
  const double limit = params_[current_limit];
  return std::clamp(params_[driver_gain] * v_cmd, -limit, limit);
}

auto FurutaSeed001Model::holding_for(const EvalContext& ctx) const {
  return [this, &ctx](std::size_t joint, std::span<const double> x, std::span<const int> mode) {
    return holding_torque_of(static_cast<Joint>(joint), ctx, x, mode);
  };
}

double FurutaSeed001Model::holding_torque_of(Joint joint, const EvalContext& ctx, std::span<const double> x,
                                             std::span<const int> mode) const {
  std::array<double, state_count> at_rest{x[theta], x[theta_dot], x[alpha], x[alpha_dot]};
  at_rest[speed_state(joint)] = 0.0;
  const int arm_mode = joint == arm_joint ? joint_stuck : mode[arm_joint];
  const int pendulum_mode = joint == pendulum_joint ? joint_stuck : mode[pendulum_joint];
  const auto t = furuta_terms<double>(inertia_, at_rest[alpha], at_rest[theta_dot], at_rest[alpha_dot]);
  const double q1 = external_arm_torque(ctx) + friction_[arm_joint].torque<double>(arm_mode, at_rest[theta_dot]);
  const double q2 = ctx.d[pendulum_torque] + friction_[pendulum_joint].torque<double>(pendulum_mode, at_rest[alpha_dot]);
  double theta_ddot = 0.0, alpha_ddot = 0.0;
  furuta_accelerations<double>(t, q1, q2, arm_mode == joint_stuck, pendulum_mode == joint_stuck, theta_ddot, alpha_ddot);
  return holding_torque(t, joint == arm_joint, joint == arm_joint ? q1 : q2, theta_ddot, alpha_ddot);
}

void FurutaSeed001Model::guards(const EvalContext& ctx, std::span<const double> x, std::span<double> g) const {
  furuta_stick_slip::guards(friction_, kSpeedStates, x, ctx.mode, holding_for(ctx), g);
}

bool FurutaSeed001Model::on_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const {
  return furuta_stick_slip::on_event(friction_, kSpeedStates, guard, x, mode, holding_for(ctx));
}

void FurutaSeed001Model::on_state_edited(std::span<double> x, std::span<int> mode) const {
  furuta_stick_slip::modes_after_edit(kSpeedStates, x, mode);
}

void FurutaSeed001Model::outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const {
  const double current = motor_current(ctx.u[0]);
  y[0] = x[theta];
  y[1] = x[alpha];
  y[2] = current;
  y[3] = params_[torque_constant] * current;
  y[4] = ctx.mode.empty() ? 0.0 : ctx.mode[arm_joint];
  y[5] = ctx.mode.empty() ? 0.0 : ctx.mode[pendulum_joint];
}

double FurutaSeed001Model::mechanical_energy(std::span<const double> x) const {
  // §1.5: E = ½ q̇ᵀ M q̇ − m2 g l21 (1 − cos α): zero upright at rest, the swing-up law's E0.
  const auto t = furuta_terms<double>(inertia_, x[alpha], x[theta_dot], x[alpha_dot]);
  const double kinetic = 0.5 * t.m11 * x[theta_dot] * x[theta_dot] + t.m12 * x[theta_dot] * x[alpha_dot] +
                         0.5 * t.m22 * x[alpha_dot] * x[alpha_dot];
  return kinetic + inertia_.c4() * (std::cos(x[alpha]) - 1.0);
}

std::vector<OperatingPoint> FurutaSeed001Model::operating_points() const {
  // The smooth friction mode is the report's linear model (§3): Coulomb dropped, viscous kept.
  const std::vector<int> smooth{joint_smooth, joint_smooth};
  return {
      {"upright", "balanced upright at rest (alpha = 0), no command", {0.0, 0.0, 0.0, 0.0}, {0.0}, {0.0, 0.0}, smooth},
      {"hanging", "hanging at rest (alpha = pi), no command", {0.0, 0.0, std::numbers::pi, 0.0}, {0.0}, {0.0, 0.0}, smooth},
  };
}

}  // namespace hilbench
