#pragma once
// The AeroShield propeller pendulum (seed 003; docs/reference/aeroshield-mcu.md section 6).
//
//   θ̈ = a·w² − b·(sin(θ+e) − sin e) − c·θ̇ − f·tanh(k_c θ̇) − k_s·exp(−(θ̇/θ̇_S)²)·θ̇/θ̇_S
//        − k_a·θ̇²·tanh(k_r θ̇) + d / J
//   ẇ = (U − w) / τ
//
// θ is measured from the resting angle (θ = 0 is the equilibrium with no thrust), w is the lagged RMS motor
// voltage, U the commanded RMS voltage (0..3.7 V), d an external torque. The identified model is written
// per unit inertia, so the friction coefficients are accelerations; J only converts external torques.
//
// Stoppers at −50° and 210° are handled as events rather than a stiff spring: CVODE's root finder stops
// the integration exactly at contact, the velocity is reversed with a restitution coefficient, and a
// slow rebound that gravity or thrust would press back is captured as a resting contact mode (θ clamped,
// θ̇ = 0) that is left when the free acceleration turns away from the stopper. This cannot tunnel at any
// speed (the guard is the angle itself, bracketed by every step) and avoids a spring stiff enough to keep
// penetration under 0.1° at 30 rad/s, which would force tiny steps in every run.
#include <algorithm>
#include <array>
#include <cmath>

#include "../autodiff_plant.hpp"

namespace hilbench {

class AeroShieldModel final : public AutoDiffPlant<AeroShieldModel> {
 public:
  enum State : std::size_t { theta, omega, motor_v, state_count };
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
    param_count
  };
  enum Guard : std::size_t { impact_low, impact_high, release_low, release_high, guard_count };
  // mode[0]: 0 free, -1 resting on the low stopper, +1 resting on the high stopper.
  enum Contact : int { free = 0, on_low = -1, on_high = 1 };

  AeroShieldModel();

  [[nodiscard]] std::string model_name() const override { return "aeroshield"; }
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

  template <class S>
  void rhs(const EvalContext& ctx, const S* x, S* xdot) const {
    xdot[motor_v] = (ctx.u[0] - x[motor_v]) / params_[motor_tau];
    if (!ctx.mode.empty() && ctx.mode[0] != free) {
      xdot[theta] = S(0.0);  // resting on a stopper: the contact force cancels the free acceleration
      xdot[omega] = S(0.0);
      return;
    }
    xdot[theta] = x[omega];
    xdot[omega] = free_acceleration<S>(x[theta], x[omega], x[motor_v], ctx.d[0]);
  }

 private:
  template <class S>
  S free_acceleration(const S& th, const S& om, const S& w, double torque) const {
    using std::exp;
    using std::sin;
    using std::tanh;
    using std::abs;
    const ParameterSet& p = params_;
    const S thrust = w > 0.0 ? S(p[thrust_a] * w * w) : S(0.0);  // the propeller only pushes one way
    const S gravity = p[gravity_b] * (sin(th + p[gravity_offset_e]) - sin_e_);
    const S viscous = p[viscous_c] * om;
    // Terms whose coefficient is zero (the defaults for Stribeck and air drag) are skipped: the
    // transcendental calls dominate the cost of a right-hand-side evaluation.
    S coulomb(0.0);
    if (p[coulomb_f] != 0.0) {
      // tanh(k_c ω) as (1 − e)/(1 + e), e = exp(−2 k_c |ω|): glibc's tanh (through expm1) took a quarter
      // of the loop of a 60 s, 100 Hz PID run on RK4 (perf); this form costs 10 ns against tanh's 17 here.
      // It is within 2.3e-16 of tanh for every argument (the cancellation in 1 − e near ω = 0 is absolute,
      // not relative: 20 million random arguments), far below any integration error, and differentiable
      // for the Jacobian (AutoDiff) as tanh is.
      const S e = exp(-2.0 * abs(p[coulomb_kc] * om));
      const S t = (1.0 - e) / (1.0 + e);
      coulomb = p[coulomb_f] * (om < 0.0 ? S(-t) : t);
    }
    S sticky(0.0);
    if (p[sticky_ks] != 0.0) {
      const S ratio = om / stribeck_speed_;
      sticky = p[sticky_ks] * exp(-ratio * ratio) * ratio;
    }
    const S air = p[air_ka] != 0.0 ? S(p[air_ka] * om * om * tanh(p[air_kr] * om)) : S(0.0);
    return thrust - gravity - viscous - coulomb - sticky - air + torque / p[inertia];
  }
  [[nodiscard]] double free_acceleration_at_rest(double th, const EvalContext& ctx, double w) const {
    return free_acceleration<double>(th, 0.0, w, ctx.d[0]);
  }

  ParameterSet params_;
  double sin_e_ = 0.0;
  double stribeck_speed_ = 1.0;
  double low_rad_ = 0.0;
  double high_rad_ = 0.0;
};

}  // namespace hilbench
