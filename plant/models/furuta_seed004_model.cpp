#include "furuta_seed004_model.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "../plant_registry.hpp"

namespace hilbench {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
using Model = FurutaSeed004Model;

const std::array<SignalSpec, Model::state_count> kStates{{
    {"theta_rad", "rad", "arm angle about the vertical motor axis"},
    {"theta_dot_rad_s", "rad/s", "arm angular velocity"},
    {"alpha_rad", "rad", "pendulum angle, 0 upright, pi hanging; positive the way an arm torque tips it"},
    {"alpha_dot_rad_s", "rad/s", "pendulum angular velocity"},
}};
const std::array<SignalSpec, 1> kInputs{{
    {"v_cmd", "V", "motor command in volts; the MCU turns it into PWM counts + direction (+-12 V, dead zone +-40 counts)"},
}};
const std::array<SignalSpec, Model::disturbance_count> kDisturbances{{
    {"arm_torque_nm", "N m", "external torque on the arm (acts like motor torque)"},
    {"pendulum_torque_nm", "N m", "external torque on the pendulum joint, positive towards +alpha"},
}};
const std::array<SignalSpec, 6> kOutputs{{
    {"theta_rad", "rad", "arm (gear-motor) encoder shaft angle (quantise with theta_counts_per_turn)"},
    {"alpha_rad", "rad", "pendulum encoder shaft angle (quantise with alpha_counts_per_turn)"},
    {"pwm_counts", "counts", "PWM duty written to the H-bridge, 0..pwm_full_scale_counts (0 inside the dead zone)"},
    {"direction", "", "H-bridge direction bit: 1 forward, -1 reverse, 0 not driven"},
    {"motor_voltage_v", "V", "averaged armature voltage the bridge delivers"},
    {"motor_torque_nm", "N m", "motor torque at the arm G1*V_m - G2*theta_dot (efficiencies and gear included)"},
}};

// Defaults are the report's Table 1 (docs/reference/seed_004.md §2.1); each preset lists every value.
const std::array<ParameterSpec, Model::param_count> kParams{{
    {"arm_inertia_kg_m2", "kg m^2", 1e-9, inf, "arm (with rotor and coupler) about the motor axis, j_a"},
    {"pendulum_mass_kg", "kg", 1e-6, inf, "pendulum mass m_p, lumped at its centre of gravity"},
    {"arm_length_m", "m", 0.0, inf, "motor axis to the pendulum pivot, L_a (Table 1 r)"},
    {"pendulum_com_m", "m", 0.0, inf, "pendulum pivot to its centre of gravity, l_p"},
    {"pendulum_inertia_kg_m2", "kg m^2", 0.0, inf, "pendulum inertia about its centre of gravity on the swing axis, j_p"},
    {"gravity_m_s2", "m/s^2", 0.0, inf, "gravitational acceleration"},
    {"arm_viscous", "N m s/rad", 0.0, inf, "arm viscous damping b_a (Table 1 B_eq)"},
    {"pendulum_viscous", "N m s/rad", 0.0, inf, "pendulum viscous damping b_p (the report: 'very small')"},
    {"torque_constant_nm_per_a", "N m/A", 0.0, inf, "motor torque constant k_t"},
    {"back_emf_v_s_per_rad", "V s/rad", 0.0, inf, "motor back-EMF constant k_m"},
    {"motor_resistance_ohm", "ohm", 1e-6, inf, "armature resistance R_m"},
    {"gear_ratio", "", 1e-6, inf, "gearbox ratio k_g (motor turns per arm turn)"},
    {"motor_efficiency", "", 0.0, 1.0, "motor efficiency eta_m"},
    {"gearbox_efficiency", "", 0.0, 1.0, "gearbox efficiency eta_g"},
    {"constants_at_output_shaft", "", 0.0, 1.0,
     "1: k_t and k_m are already output-shaft values, so k_g does not multiply them; 0: the report's printed "
     "formula tau = eta_m eta_g k_t k_g (V - k_g k_m theta_dot)/R_m"},
    {"supply_voltage_v", "V", 0.0, inf, "H-bridge supply (the 12 V battery): full-scale duty delivers this"},
    {"pwm_full_scale_counts", "counts", 1.0, inf, "PWM duty counts for 100 % (8-bit analogWrite: 255)"},
    {"pwm_dead_zone_counts", "counts", 0.0, inf, "duty counts below which the motor is not actuated (report: 40)"},
    {"theta_counts_per_turn", "counts", 1.0, inf, "arm (gear-motor) encoder counts per arm turn after x4 decoding"},
    {"alpha_counts_per_turn", "counts", 1.0, inf, "pendulum encoder counts per turn after x4 decoding (600 PPR: 2400)"},
}};

HILBENCH_REGISTRATION = register_plant_model<FurutaSeed004Model>(
    "furuta-seed004", "ESP32 rotary (Furuta) pendulum (seed 004): lumped two-link model, geared DC motor, PWM dead zone");

}  // namespace

FurutaSeed004Model::FurutaSeed004Model() : params_(kParams) {}

std::span<const SignalSpec> FurutaSeed004Model::state_specs() const { return kStates; }
std::span<const SignalSpec> FurutaSeed004Model::input_specs() const { return kInputs; }
std::span<const SignalSpec> FurutaSeed004Model::disturbance_specs() const { return kDisturbances; }
std::span<const SignalSpec> FurutaSeed004Model::output_specs() const { return kOutputs; }
std::span<const ParameterSpec> FurutaSeed004Model::parameter_specs() const { return kParams; }

void FurutaSeed004Model::parameters_changed() {
  const ParameterSet& p = params_;
  // The report's pendulum is a point mass at l_p plus j_p on its swing axis only (its inertia about the
  // vertical is ignored, §1.4), so I2zz = j_p and the other pendulum inertias are zero.
  inertia_ = {p[arm_inertia], p[pendulum_mass], p[arm_length], p[pendulum_com], 0.0, 0.0, p[pendulum_inertia], 0.0,
              p[gravity]};
  motor_ = {p[torque_constant], p[back_emf_constant], p[motor_resistance], p[gear_ratio],
            p[motor_efficiency], p[gearbox_efficiency], p[constants_at_output_shaft] >= 0.5};
  bridge_ = {p[supply_voltage], p[pwm_full_scale], p[pwm_dead_zone]};
}

void FurutaSeed004Model::condition_inputs(std::span<double> u) const { u[0] = bridge_.armature_volts(u[0]); }

void FurutaSeed004Model::outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const {
  const double volts = ctx.u[0];
  const double counts = bridge_.counts_of_volts(volts);
  y[0] = x[theta];
  y[1] = x[alpha];
  y[2] = std::abs(counts);
  y[3] = counts > 0.0 ? 1.0 : counts < 0.0 ? -1.0 : 0.0;
  y[4] = volts;
  y[5] = motor_.torque<double>(volts, x[theta_dot]);
}

double FurutaSeed004Model::mechanical_energy(std::span<const double> x) const {
  // ½ q̇ᵀ M q̇ + m_p g l_p (cos α − 1): zero upright at rest, −2 m_p g l_p hanging (the swing-up's E, §1.10).
  const auto t = furuta_terms<double>(inertia_, -x[alpha], x[theta_dot], -x[alpha_dot]);
  const double kinetic = 0.5 * t.m11 * x[theta_dot] * x[theta_dot] - t.m12 * x[theta_dot] * x[alpha_dot] +
                         0.5 * t.m22 * x[alpha_dot] * x[alpha_dot];
  return kinetic + inertia_.c4() * (std::cos(x[alpha]) - 1.0);
}

std::vector<OperatingPoint> FurutaSeed004Model::operating_points() const {
  return {
      {"upright", "balanced upright at rest (alpha = 0), no command", {0.0, 0.0, 0.0, 0.0}, {0.0}, {0.0, 0.0}, {}},
      {"hanging", "hanging at rest (alpha = pi), no command", {0.0, 0.0, std::numbers::pi, 0.0}, {0.0}, {0.0, 0.0}, {}},
  };
}

}  // namespace hilbench
