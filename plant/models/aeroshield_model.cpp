#include "aeroshield_model.hpp"

#include <numbers>

#include "../plant_registry.hpp"

namespace hilbench {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double inf = std::numeric_limits<double>::infinity();

const std::array<SignalSpec, AeroShieldModel::max_state_count> kStates{{
    {"theta_rad", "rad", "pendulum angle from the resting angle (positive: the way thrust pushes)"},
    {"omega_rad_s", "rad/s", "pendulum angular velocity"},
    {"motor_v", "V", "lagged RMS motor voltage w (first-order motor/propeller dynamics)"},
    {"motor_lead_v", "V", "the voltage the motor sees after the lead lag tau2 (aeroshield-motor2 only)"},
}};
const std::array<SignalSpec, 1> kInputs{{{"u_vrms", "V", "commanded RMS motor voltage, 0..u_max_vrms"}}};
const std::array<SignalSpec, 1> kDisturbances{{{"torque_nm", "N m", "external torque on the pendulum"}}};
const std::array<SignalSpec, 4> kOutputs{{
    {"theta_deg", "deg", "pendulum angle"},
    {"omega_deg_s", "deg/s", "pendulum angular velocity"},
    {"thrust_rad_s2", "rad/s^2", "angular acceleration produced by the propeller"},
    {"contact", "", "0 free, -1 resting on the low stopper, +1 resting on the high stopper"},
}};
const std::array<GuardSpec, AeroShieldModel::guard_count> kGuards{{
    {"impact_low", -1},
    {"impact_high", -1},
    {"release_low", -1},
    {"release_high", -1},
}};

// Defaults of the shipped preset are the identified model of docs/reference/aeroshield-mcu.md section 6; the schema only
// bounds what is physically meaningful.
const std::array<ParameterSpec, AeroShieldModel::max_param_count> kParams{{
    {"thrust_a", "rad/(s^2 V^2)", 0.0, inf, "thrust acceleration per squared lagged motor voltage", true},
    {"gravity_b", "1/s^2", 0.0, inf, "gravity acceleration coefficient (small-angle w0^2 = b cos e)", true},
    {"gravity_offset_e", "rad", -1.5, 1.5, "offset of the gravity term (sin(θ+e) − sin e)", true},
    {"viscous_c", "1/s", 0.0, inf, "viscous friction (seed eq. 7, per unit inertia)", true},
    {"coulomb_f", "rad/s^2", 0.0, inf, "Coulomb friction level (seed eq. 8, per unit inertia)", true},
    {"coulomb_kc", "s/rad", 0.0, inf, "Coulomb tanh smoothing coefficient k_c"},
    {"sticky_ks", "rad/s^2", 0.0, inf, "Stribeck 'sticky' friction coefficient k_s (seed eq. 12)"},
    {"sticky_breakaway_rad_s", "rad/s", 1e-6, inf, "breakaway speed; Stribeck speed = sqrt(2) times it (eq. 13)"},
    {"air_ka", "1/rad", 0.0, inf, "air drag coefficient k_a (seed eq. 15, per unit inertia)"},
    {"air_kr", "s/rad", 0.0, inf, "air drag tanh smoothing coefficient k_r"},
    {"motor_tau_s", "s", 1e-5, inf, "motor/propeller time constant τ", true},
    {"u_max_vrms", "V", 0.0, inf, "largest RMS motor voltage (PWM 255)"},
    {"inertia_kg_m2", "kg m^2", 1e-9, inf, "pendulum inertia about the pivot; converts external torques"},
    {"stopper_low_deg", "deg", -180.0, 0.0, "lower physical stopper"},
    {"stopper_high_deg", "deg", 0.0, 360.0, "upper physical stopper"},
    {"stopper_restitution", "", 0.0, 0.99, "coefficient of restitution at a stopper"},
    {"stopper_capture_rad_s", "rad/s", 0.0, inf, "rebound speed below which the pendulum comes to rest on a stopper"},
    // Structure terms, off unless a plant file names them (docs/identify.md#model-structure-cross-validated-on-the-shared-record).
    {"thrust_exponent", "", 1.0, 3.0, "thrust = thrust_a * w^p; 2 (default) is the propeller's thrust ~ speed^2 with speed ~ voltage", false, 2.0},
    {"thrust_deadband_v", "V", 0.0, inf, "lagged voltage below which the propeller gives no thrust (the motor's static friction): thrust = a (w - w0)^p (0, default: none)", false, 0.0},
    {"motor_load_q", "1/V", 0.0, inf, "propeller load on the motor: tau dw/dt = U - w - q w^2 (0, default: none)", false, 0.0},
    // The second-order variant only (aeroshield-motor2).
    {"motor_tau2_s", "s", 1e-5, inf, "lead lag in front of the motor: U -> tau2 -> v -> tau -> w (aeroshield-motor2)", true},
}};

HILBENCH_REGISTRATION = register_plant_model<AeroShieldModel>(
    "aeroshield", "AeroShield propeller pendulum (seed 003): identified model with motor lag and stoppers");
HILBENCH_REGISTRATION = PlantModelRegistry::instance().add(
    {"aeroshield-motor2", "AeroShield with a second-order motor (a lead lag motor_tau2_s in front of the motor lag): model-structure study",
     [] { return std::make_unique<AeroShieldModel>(AeroShieldModel::Motor::second_order); }});

constexpr std::size_t state_count(AeroShieldModel::Motor motor) { return motor == AeroShieldModel::Motor::first_order ? 3 : 4; }

}  // namespace

AeroShieldModel::AeroShieldModel(Motor motor)
    : motor_(motor),
      params_(std::span<const ParameterSpec>(kParams).first(motor == Motor::first_order ? param_count : max_param_count)) {}

std::span<const SignalSpec> AeroShieldModel::state_specs() const { return std::span<const SignalSpec>(kStates).first(state_count(motor_)); }
std::span<const SignalSpec> AeroShieldModel::input_specs() const { return kInputs; }
std::span<const SignalSpec> AeroShieldModel::disturbance_specs() const { return kDisturbances; }
std::span<const SignalSpec> AeroShieldModel::output_specs() const { return kOutputs; }
std::span<const ParameterSpec> AeroShieldModel::parameter_specs() const { return params_.schema(); }
std::span<const GuardSpec> AeroShieldModel::guard_specs() const { return kGuards; }

void AeroShieldModel::parameters_changed() {
  k_ = coefficients_of<double>([this](std::size_t index) { return params_[index]; });
  low_rad_ = params_[stopper_low_deg] * kDegToRad;
  high_rad_ = params_[stopper_high_deg] * kDegToRad;
}

void AeroShieldModel::condition_inputs(std::span<double> u) const {
  u[0] = std::isfinite(u[0]) ? std::clamp(u[0], 0.0, params_[u_max]) : 0.0;
}

void AeroShieldModel::guards(const EvalContext& ctx, std::span<const double> x, std::span<double> g) const {
  for (std::size_t i = 0; i < guard_count; ++i) g[i] = guard_with<double>(k_, i, ctx, x.data());
}

bool AeroShieldModel::on_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const {
  switch (guard) {
    case impact_low:
    case impact_high: {
      if (mode[0] != free) return false;
      const bool low = guard == impact_low;
      const double limit = low ? low_rad_ : high_rad_;
      const double rebound = -params_[stopper_restitution] * x[omega];
      x[theta] = limit;  // the root finder stops within tolerance of the contact; put it exactly there
      const double pressing = free_acceleration_at_rest(limit, ctx, x[motor_v]);
      const bool pressed_back = low ? pressing <= 0.0 : pressing >= 0.0;
      if (std::abs(rebound) < params_[stopper_capture] && pressed_back) {
        x[omega] = 0.0;
        mode[0] = low ? on_low : on_high;
      } else {
        x[omega] = rebound;
      }
      return true;
    }
    case release_low:
    case release_high:
      if (mode[0] == free) return false;
      mode[0] = free;
      x[omega] = 0.0;
      return true;
    default:
      return false;
  }
}

void AeroShieldModel::on_state_edited(std::span<double> x, std::span<int> mode) const {
  // An external edit (tap, hold) may move the pendulum off a stopper or past it.
  if (mode[0] == on_low && x[omega] > 0.0) mode[0] = free;
  if (mode[0] == on_high && x[omega] < 0.0) mode[0] = free;
  if (mode[0] != free) x[omega] = 0.0;
  x[theta] = std::clamp(x[theta], low_rad_, high_rad_);
}

void AeroShieldModel::outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const {
  y[0] = x[theta] / kDegToRad;
  y[1] = x[omega] / kDegToRad;
  y[2] = thrust_of<double>(k_, x[motor_v]);
  y[3] = ctx.mode.empty() ? 0.0 : ctx.mode[0];
}

std::vector<OperatingPoint> AeroShieldModel::operating_points() const {
  // θ = 0 is the rest angle by construction: hanging with the motor off is the one equilibrium at u = 0.
  return {{"hanging", "at rest at the resting angle, motor off", std::vector<double>(state_count(motor_), 0.0), {0.0}, {0.0}, {free}}};
}

bool AeroShieldModel::differentiable(std::size_t index) const {
  // The stoppers, restitution and capture speed shape only the jumps; u_max only clamps the input.
  switch (index) {
    case u_max:
    case stopper_low_deg:
    case stopper_high_deg:
    case stopper_restitution:
    case stopper_capture: return false;
    default: return index < params_.size();
  }
}

void AeroShieldModel::jump_tangent(std::size_t guard, const EvalContext&, std::span<const double>, const EvalContext& after,
                                   std::span<double> v, std::size_t m) const {
  // h_x of on_event: an impact puts θ on the stopper (a constant) and θ̇ to −r θ̇, or to 0 when captured;
  // a release sets θ̇ to 0 (it is 0 already while resting). The motor is untouched.
  const bool impact = guard == impact_low || guard == impact_high;
  const double velocity_factor = impact && after.mode[0] == free ? -params_[stopper_restitution] : 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    if (impact) v[theta * m + j] = 0.0;
    v[omega * m + j] *= velocity_factor;
  }
}

double AeroShieldModel::mechanical_energy(std::span<const double> x) const {
  // Per unit inertia: ½θ̇² + V(θ) with V' = b(sin(θ+e) − sin e), V(0) = 0; scaled by J to joules.
  const double e = params_[gravity_offset_e];
  const double potential = params_[gravity_b] * (std::cos(e) - std::cos(x[theta] + e) - x[theta] * k_.sin_e);
  return params_[inertia] * (0.5 * x[omega] * x[omega] + potential);
}

}  // namespace hilbench
