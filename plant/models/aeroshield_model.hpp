#pragma once
// The AeroShield propeller pendulum (seed 003; docs/reference/aeroshield-mcu.md section 6).
//
//   θ̈ = a·max(w − w₀, 0)^p − b·(sin(θ+e) − sin e) − c·θ̇ − f·tanh(k_c θ̇) − k_s·exp(−(θ̇/θ̇_S)²)·θ̇/θ̇_S
//        − k_a·θ̇²·tanh(k_r θ̇) + d / J
//   τ ẇ = U − w − q·w²
//
// θ is measured from the resting angle (θ = 0 is the equilibrium with no thrust), w is the lagged RMS motor
// voltage, U the commanded RMS voltage (0..3.7 V), d an external torque. The identified model is written
// per unit inertia, so the friction coefficients are accelerations; J only converts external torques.
//
// Three thrust-path structure terms are off by default, each tried by cross-validation on the shared
// record (docs/identify.md#model-structure-cross-validated-on-the-shared-record): the deadband w₀ (0: none;
// a small DC motor's static friction, which its current must overcome before the propeller turns), the
// exponent p (2: a propeller's thrust ∝ speed² with speed ∝ voltage) and the propeller's load on the motor
// q (0: none; a drag torque ∝ speed² draws a current whose resistive drop makes w, the speed in volts of
// back-EMF, settle at U = w + q w²). A second variant, "aeroshield-motor2", adds a lag in front of the motor
// (U → τ₂ → v → τ → w; a driver or electrical pole): one more state, so a model of its own.
//
// Stoppers at −50° and 210° are handled as events rather than a stiff spring: CVODE's root finder stops
// the integration exactly at contact, the velocity is reversed with a restitution coefficient, and a
// slow rebound that gravity or thrust would press back is captured as a resting contact mode (θ clamped,
// θ̇ = 0) that is left when the free acceleration turns away from the stopper. This cannot tunnel at any
// speed (the guard is the angle itself, bracketed by every step) and avoids a spring stiff enough to keep
// penetration under 0.1° at 30 rad/s, which would force tiny steps in every run.
//
// Parameter sensitivities (identify's exact Jacobian): the equations read their parameters through
// AeroShieldCoefficients<T>, double for simulation and a seeded autodiff scalar for ∂f/∂p. At an impact
// θ⁺ = limit and θ̇⁺ = −r θ̇⁻ (or 0 when captured), so the angle's sensitivity is reset and the
// velocity's scaled by −r, plus the impact instant's own sensitivity (parameter_sensitivity.hpp); resting
// on a stopper θ and θ̇ are fixed, so their sensitivities stay zero, while the motor's keep evolving; a
// release is a located event at zero free acceleration, where the flow is continuous. The stopper angles,
// restitution, capture speed and u_max enter only jumps or the input clamp: not differentiated.
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include "../autodiff_plant.hpp"

namespace hilbench {

// Every coefficient the equations read, in the scalar T of the parameters (double, or seeded for
// sensitivities), with the derived ones (sin e, the Stribeck speed) computed once per parameter change.
template <class T>
struct AeroShieldCoefficients {
  T thrust_a, thrust_exponent, thrust_deadband, gravity_b, gravity_offset_e, sin_e, viscous_c, coulomb_f, coulomb_kc, sticky_ks, stribeck_speed,
      air_ka, air_kr, motor_tau, motor_load_q, motor_tau2, inertia;
};

class AeroShieldModel final : public AutoDiffPlant<AeroShieldModel>, public AutoDiffSensitivity<AeroShieldModel, AeroShieldCoefficients> {
 public:
  // motor_lead_v only in the second-order motor variant.
  enum State : std::size_t { theta, omega, motor_v, motor_lead_v, max_state_count };
  enum Param : std::size_t {
    thrust_a,
    gravity_b,
    gravity_offset_e,
    viscous_c,
    coulomb_f,
    coulomb_kc,
    sticky_ks,
    sticky_breakaway,
    air_ka,
    air_kr,
    motor_tau,
    u_max,
    inertia,
    stopper_low_deg,
    stopper_high_deg,
    stopper_restitution,
    stopper_capture,
    thrust_exponent,
    thrust_deadband,
    motor_load_q,
    param_count,            // of the first-order model
    motor_tau2 = param_count,  // the second-order variant's lead lag
    max_param_count
  };
  enum Guard : std::size_t { impact_low, impact_high, release_low, release_high, guard_count };
  // mode[0]: 0 free, -1 resting on the low stopper, +1 resting on the high stopper.
  enum Contact : int { free = 0, on_low = -1, on_high = 1 };
  enum class Motor { first_order, second_order };

  explicit AeroShieldModel(Motor motor = Motor::first_order);

  [[nodiscard]] std::string model_name() const override { return motor_ == Motor::first_order ? "aeroshield" : "aeroshield-motor2"; }
  [[nodiscard]] std::span<const SignalSpec> state_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> input_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> disturbance_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> output_specs() const override;
  [[nodiscard]] std::span<const ParameterSpec> parameter_specs() const override;
  [[nodiscard]] ParameterSet& parameters() override { return params_; }
  [[nodiscard]] const ParameterSet& parameters() const override { return params_; }
  void parameters_changed() override;
  [[nodiscard]] std::vector<int> initial_mode() const override { return {free}; }
  void condition_inputs(std::span<double> u) const override;

  [[nodiscard]] std::span<const GuardSpec> guard_specs() const override;
  void guards(const EvalContext& ctx, std::span<const double> x, std::span<double> g) const override;
  bool on_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const override;
  void on_state_edited(std::span<double> x, std::span<int> mode) const override;
  void outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const override;
  [[nodiscard]] double mechanical_energy(std::span<const double> x) const override;
  [[nodiscard]] std::vector<OperatingPoint> operating_points() const override;
  [[nodiscard]] std::optional<TapTarget> tap_target() const override { return TapTarget{theta, omega, params_[inertia]}; }
  [[nodiscard]] const ParameterSensitivity* parameter_sensitivity() const override { return this; }
  [[nodiscard]] ParameterSensitivity* parameter_sensitivity() override { return this; }

  // ParameterSensitivity
  [[nodiscard]] bool differentiable(std::size_t index) const override;
  void jump_tangent(std::size_t guard, const EvalContext& before, std::span<const double> x_minus, const EvalContext& after,
                    std::span<double> v, std::size_t m) const override;

  template <class S>
  void rhs(const EvalContext& ctx, const S* x, S* xdot) const {
    rhs_with<S>(k_, ctx, x, xdot);
  }

  // AutoDiffSensitivity's hooks (autodiff_plant.hpp).
  template <class T, class Value>
  AeroShieldCoefficients<T> coefficients_of(Value value) const {
    using std::sin;
    AeroShieldCoefficients<T> k;
    k.thrust_a = value(thrust_a);
    k.thrust_exponent = value(thrust_exponent);
    k.thrust_deadband = value(thrust_deadband);
    k.gravity_b = value(gravity_b);
    k.gravity_offset_e = value(gravity_offset_e);
    k.sin_e = sin(k.gravity_offset_e);
    k.viscous_c = value(viscous_c);
    k.coulomb_f = value(coulomb_f);
    k.coulomb_kc = value(coulomb_kc);
    k.sticky_ks = value(sticky_ks);
    k.stribeck_speed = std::sqrt(2.0) * value(sticky_breakaway);
    k.air_ka = value(air_ka);
    k.air_kr = value(air_kr);
    k.motor_tau = value(motor_tau);
    k.motor_load_q = value(motor_load_q);
    k.motor_tau2 = motor_ == Motor::second_order ? value(motor_tau2) : T(0.0);
    k.inertia = value(inertia);
    return k;
  }

  template <class S, class T>
  void rhs_with(const AeroShieldCoefficients<T>& k, const EvalContext& ctx, const S* x, S* xdot) const {
    if (motor_ == Motor::first_order) {
      xdot[motor_v] = motor_rate<S>(k, S(ctx.u[0]), x[motor_v]);
    } else {
      xdot[motor_lead_v] = (ctx.u[0] - x[motor_lead_v]) / k.motor_tau2;
      xdot[motor_v] = motor_rate<S>(k, x[motor_lead_v], x[motor_v]);
    }
    if (!ctx.mode.empty() && ctx.mode[0] != free) {
      xdot[theta] = S(0.0);  // resting on a stopper: the contact force cancels the free acceleration
      xdot[omega] = S(0.0);
      return;
    }
    xdot[theta] = x[omega];
    xdot[omega] = free_acceleration<S>(k, x[theta], x[omega], x[motor_v], ctx.d[0]);
  }

  template <class S, class T>
  S guard_with(const AeroShieldCoefficients<T>& k, std::size_t guard, const EvalContext& ctx, const S* x) const {
    // Every guard is positive while nothing happens and falls through zero at its event; guards that do
    // not apply in the current mode are held at a constant 1.
    const int contact = ctx.mode[0];
    switch (guard) {
      case impact_low: return contact == free ? S(x[theta] - low_rad_) : S(1.0);
      case impact_high: return contact == free ? S(high_rad_ - x[theta]) : S(1.0);
      case release_low: return contact == on_low ? S(-free_acceleration<S>(k, S(low_rad_), S(0.0), x[motor_v], ctx.d[0])) : S(1.0);
      case release_high: return contact == on_high ? free_acceleration<S>(k, S(high_rad_), S(0.0), x[motor_v], ctx.d[0]) : S(1.0);
      default: return S(1.0);
    }
  }

 private:
  // τ ẇ = v − w − q w², v the voltage the motor sees.
  template <class S, class T>
  static S motor_rate(const AeroShieldCoefficients<T>& k, const S& v, const S& w) {
    if (is_inactive(k.motor_load_q)) return (v - w) / k.motor_tau;
    return (v - w - k.motor_load_q * w * w) / k.motor_tau;
  }
  // a·(w − w₀)^p above the deadband w₀, 0 below it: the propeller only pushes one way.
  template <class S, class T>
  static S thrust_of(const AeroShieldCoefficients<T>& k, const S& w) {
    if (!is_inactive(k.thrust_deadband)) return thrust_above<S>(k, S(w - k.thrust_deadband));
    return thrust_above<S>(k, w);
  }
  template <class S, class T>
  static S thrust_above(const AeroShieldCoefficients<T>& k, const S& v) {
    if (!(v > 0.0)) return S(0.0);
    if (is_exactly(k.thrust_exponent, 2.0)) return S(k.thrust_a * v * v);
    if constexpr (std::is_same_v<T, double>) {
      using std::pow;
      return k.thrust_a * pow(v, k.thrust_exponent);
    } else {
      using std::exp;
      using std::log;
      return k.thrust_a * exp(k.thrust_exponent * log(v));
    }
  }
  template <class S, class T>
  S free_acceleration(const AeroShieldCoefficients<T>& k, const S& th, const S& om, const S& w, double torque) const {
    using std::exp;
    using std::sin;
    using std::tanh;
    using std::abs;
    const S thrust = thrust_of<S>(k, w);
    const S gravity = k.gravity_b * (sin(th + k.gravity_offset_e) - k.sin_e);
    const S viscous = k.viscous_c * om;
    // Terms whose coefficient is zero (the defaults for Stribeck and air drag) are skipped: the
    // transcendental calls dominate the cost of a right-hand-side evaluation.
    S coulomb(0.0);
    if (!is_inactive(k.coulomb_f)) {
      // tanh(k_c ω) as (1 − e)/(1 + e), e = exp(−2 k_c |ω|): glibc's tanh (through expm1) took a quarter
      // of the loop of a 60 s, 100 Hz PID run on RK4 (perf); this form costs 10 ns against tanh's 17 here.
      // It is within 2.3e-16 of tanh for every argument (the cancellation in 1 − e near ω = 0 is absolute,
      // not relative: 20 million random arguments), far below any integration error, and differentiable
      // for the Jacobian (AutoDiff) as tanh is.
      const S e = exp(-2.0 * abs(k.coulomb_kc * om));
      const S t = (1.0 - e) / (1.0 + e);
      coulomb = k.coulomb_f * (om < 0.0 ? S(-t) : t);
    }
    S sticky(0.0);
    if (!is_inactive(k.sticky_ks)) {
      const S ratio = om / k.stribeck_speed;
      sticky = k.sticky_ks * exp(-ratio * ratio) * ratio;
    }
    const S air = !is_inactive(k.air_ka) ? S(k.air_ka * om * om * tanh(k.air_kr * om)) : S(0.0);
    return thrust - gravity - viscous - coulomb - sticky - air + torque / k.inertia;
  }
  [[nodiscard]] double free_acceleration_at_rest(double th, const EvalContext& ctx, double w) const {
    return free_acceleration<double>(k_, th, 0.0, w, ctx.d[0]);
  }

  Motor motor_;
  ParameterSet params_;
  AeroShieldCoefficients<double> k_{};
  double low_rad_ = 0.0;
  double high_rad_ = 0.0;
};

}  // namespace hilbench
