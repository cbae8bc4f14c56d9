#include "furuta_seed000_model.hpp"
#include "furuta_stick_slip.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "../plant_registry.hpp"

namespace hilbench {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
using Model = FurutaSeed000Model;

const std::array<SignalSpec, Model::state_count> kStates{{
    {"theta_rad", "rad", "arm angle, positive counter-clockwise seen from above"},
    {"theta_dot_rad_s", "rad/s", "arm angular velocity"},
    {"alpha_rad", "rad", "pendulum angle, 0 upright, pi hanging, positive clockwise seen from the arm's end"},
    {"alpha_dot_rad_s", "rad/s", "pendulum angular velocity"},
}};
const std::array<SignalSpec, 1> kInputs{{{"v_cmd", "V", "command voltage to the current driver (clamped to +-command_limit_v)"}}};
const std::array<SignalSpec, Model::disturbance_count> kDisturbances{{
    {"arm_torque_nm", "N m", "external torque on the arm (acts like motor torque; cable, hand)"},
    {"pendulum_torque_nm", "N m", "external torque on the pendulum joint"},
}};
const std::array<SignalSpec, 6> kOutputs{{
    {"theta_rad", "rad", "arm encoder shaft angle (quantise with theta_counts_per_turn)"},
    {"alpha_rad", "rad", "pendulum encoder shaft angle (quantise with alpha_counts_per_turn)"},
    {"motor_current_a", "A", "motor current delivered by the driver"},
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

// Defaults are the report's values (docs/reference/seed_000.md §2, §10); the preset lists them all.
const std::array<ParameterSpec, Model::param_count> kParams{{
    {"arm_inertia_kg_m2", "kg m^2", 1e-9, inf, "arm + rotor about the motor axis (I1zt = SolidWorks arm + fitted rotor)"},
    {"pendulum_mass_kg", "kg", 1e-6, inf, "pendulum mass m2"},
    {"arm_length_m", "m", 0.0, inf, "motor axis to the pendulum's plane along the arm, l1"},
    {"pendulum_com_m", "m", 0.0, inf, "pendulum pivot to its centre of mass, l2c"},
    {"pendulum_ixx_kg_m2", "kg m^2", 0.0, inf, "pendulum inertia about its long axis at the COM, I2xx"},
    {"pendulum_iyy_kg_m2", "kg m^2", 0.0, inf, "pendulum inertia I2yy at the COM"},
    {"pendulum_izz_kg_m2", "kg m^2", 0.0, inf, "pendulum inertia about its pivot axis at the COM, I2zz"},
    {"pendulum_ixz_kg_m2", "kg m^2", -inf, inf, "pendulum product of inertia I2xz (C3 = m2 l1 l2c - I2xz)"},
    {"gravity_m_s2", "m/s^2", 0.0, inf, "gravitational acceleration"},
    {"arm_viscous_forward", "N m s/rad", 0.0, inf, "arm viscous damping for positive speed (btf)", true},
    {"arm_viscous_reverse", "N m s/rad", 0.0, inf, "arm viscous damping for negative speed (btr)", true},
    {"arm_coulomb_forward_nm", "N m", 0.0, inf, "arm Coulomb friction opposing positive speed (Tctf)", true},
    {"arm_coulomb_reverse_nm", "N m", 0.0, inf, "arm Coulomb friction opposing negative speed (Tctr)", true},
    {"pendulum_viscous", "N m s/rad", 0.0, inf, "pendulum viscous damping (ba)", true},
    {"pendulum_coulomb_nm", "N m", 0.0, inf, "pendulum Coulomb friction, both directions (Tca)", true},
    {"static_ratio", "", 1.0, inf, "break-away friction / kinetic friction (staticRatio, 1 in the full model)"},
    {"driver_gain_a_per_v", "A/V", 0.0, inf, "current driver transconductance Ka"},
    {"torque_constant_nm_per_a", "N m/A", 0.0, inf, "motor torque constant Kt (fitted)", true},
    {"back_emf_v_s_per_rad", "V s/rad", 0.0, inf, "motor back-EMF constant Kb"},
    {"motor_resistance_ohm", "ohm", 1e-6, inf, "motor winding resistance Rm"},
    {"supply_voltage_v", "V", 0.0, inf, "driver supply voltage"},
    {"command_limit_v", "V", 0.0, inf, "command saturation (the amplifier's current limit as a voltage)"},
    {"theta_counts_per_turn", "counts", 1.0, inf, "arm encoder counts per turn after quadrature decoding"},
    {"alpha_counts_per_turn", "counts", 1.0, inf, "pendulum encoder counts per turn after quadrature decoding"},
}};

HILBENCH_REGISTRATION = register_plant_model<FurutaSeed000Model>(
    "furuta-seed000", "Michigan rotary (Furuta) pendulum (seed 000): two-link model, stick-slip friction, current driver");

constexpr furuta_stick_slip::SpeedStates kSpeedStates{Model::theta_dot, Model::alpha_dot};
static_assert(Model::guard_count == furuta_stick_slip::kGuardCount && Model::pendulum_stop == furuta_stick_slip::kGuardsPerJoint);

}  // namespace

FurutaSeed000Model::FurutaSeed000Model() : params_(kParams) {}

std::span<const SignalSpec> FurutaSeed000Model::state_specs() const { return kStates; }
std::span<const SignalSpec> FurutaSeed000Model::input_specs() const { return kInputs; }
std::span<const SignalSpec> FurutaSeed000Model::disturbance_specs() const { return kDisturbances; }
std::span<const SignalSpec> FurutaSeed000Model::output_specs() const { return kOutputs; }
std::span<const ParameterSpec> FurutaSeed000Model::parameter_specs() const { return kParams; }
std::span<const GuardSpec> FurutaSeed000Model::guard_specs() const { return kGuards; }

void FurutaSeed000Model::parameters_changed() {
  k_ = coefficients_of<double>([this](std::size_t index) { return params_[index]; });
}

void FurutaSeed000Model::condition_inputs(std::span<double> u) const {
  const double limit = params_[command_limit];
  u[0] = std::isfinite(u[0]) ? std::clamp(u[0], -limit, limit) : 0.0;
}

auto FurutaSeed000Model::holding_for(const EvalContext& ctx) const {
  return [this, &ctx](std::size_t joint, std::span<const double> x, std::span<const int> mode) {
    return holding_with<double>(k_, static_cast<Joint>(joint), ctx, x.data(), mode);
  };
}

void FurutaSeed000Model::guards(const EvalContext& ctx, std::span<const double> x, std::span<double> g) const {
  furuta_stick_slip::guards(k_.friction, kSpeedStates, x, ctx.mode, holding_for(ctx), g);
}

bool FurutaSeed000Model::on_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const {
  return furuta_stick_slip::on_event(k_.friction, kSpeedStates, guard, x, mode, holding_for(ctx));
}

void FurutaSeed000Model::on_state_edited(std::span<double> x, std::span<int> mode) const {
  furuta_stick_slip::modes_after_edit(kSpeedStates, x, mode);
}

void FurutaSeed000Model::outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const {
  const double current = motor_current<double>(ctx.u[0], x[theta_dot]);
  y[0] = x[theta];
  y[1] = x[alpha];
  y[2] = current;
  y[3] = k_.torque_constant * current;
  y[4] = ctx.mode.empty() ? 0.0 : ctx.mode[arm_joint];
  y[5] = ctx.mode.empty() ? 0.0 : ctx.mode[pendulum_joint];
}

double FurutaSeed000Model::mechanical_energy(std::span<const double> x) const {
  // ½ q̇ᵀ M q̇ + C4 (cos α − 1): zero upright at rest, −2·C4 hanging at rest (the appendix totalEnergy).
  const auto t = furuta_terms<double>(k_.inertia, x[alpha], x[theta_dot], x[alpha_dot]);
  const double kinetic = 0.5 * t.m11 * x[theta_dot] * x[theta_dot] + t.m12 * x[theta_dot] * x[alpha_dot] +
                         0.5 * t.m22 * x[alpha_dot] * x[alpha_dot];
  return kinetic + k_.inertia.c4() * (std::cos(x[alpha]) - 1.0);
}

bool FurutaSeed000Model::differentiable(std::size_t index) const {
  // The command limit only clamps the input; the encoder resolutions are the sensors', not the dynamics'.
  return index < param_count && index != command_limit && index != theta_counts_per_turn && index != alpha_counts_per_turn;
}

void FurutaSeed000Model::jump_tangent(std::size_t guard, const EvalContext&, std::span<const double>, const EvalContext&,
                                      std::span<double> v, std::size_t m) const {
  // A joint's speed reaching zero sets that speed to zero; a break-away changes only the mode.
  if (guard % furuta_stick_slip::kGuardsPerJoint != 0) return;
  const std::size_t speed = guard == arm_stop ? theta_dot : alpha_dot;
  for (std::size_t j = 0; j < m; ++j) v[speed * m + j] = 0.0;
}

std::vector<OperatingPoint> FurutaSeed000Model::operating_points() const {
  // The smooth friction mode is the model the report linearises: Coulomb dropped, arm damping averaged.
  const std::vector<int> smooth{joint_smooth, joint_smooth};
  return {
      {"upright", "balanced upright at rest (alpha = 0), no command", {0.0, 0.0, 0.0, 0.0}, {0.0}, {0.0, 0.0}, smooth},
      {"hanging", "hanging at rest (alpha = pi), no command", {0.0, 0.0, std::numbers::pi, 0.0}, {0.0}, {0.0, 0.0}, smooth},
  };
}

}  // namespace hilbench
