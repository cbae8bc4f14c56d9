#pragma once
// The ESP32 rotary (Furuta) pendulum with swing-up of seed 004 (docs/reference/seed_004.md): the report's
// lumped-mass two-link model (pendulum mass at l_p with its own inertia j_p about its centre of mass, the
// pendulum's inertia about the vertical ignored, §1.4/§1.10), arm and pendulum viscous damping, and the
// geared DC motor behind a PWM H-bridge on a 12 V battery (geared_motor_pwm.hpp):
//
//   v_cmd ── ±12 V ── PWM counts ── dead zone ±40 counts ── PWM + direction ── V_m ── τ = G1·V_m − G2·θ̇
//
// State [θ, θ̇, α, α̇] as furuta-seed000 (so the same LQR host code works), α = 0 upright, α = π hanging.
// The report's numeric model uses x = [θ, α, θ̇, α̇] and the "−" coupling sign (its kinematics, and the
// sign its printed A and B have: an arm torque tips the pendulum towards +α). furuta_dynamics.hpp is
// written with the opposite sense of α, so this model evaluates it at −α and flips the pendulum row back.
// The sensors are the pendulum's 600 PPR encoder (2400 counts/turn after x4 decoding) and the gear
// motor's encoder on the arm; the outputs are their shaft angles and furuta_encoder.hpp counts them.
#include "../autodiff_plant.hpp"
#include "furuta_dynamics.hpp"
#include "geared_motor_pwm.hpp"

namespace hilbench {

class FurutaSeed004Model final : public AutoDiffPlant<FurutaSeed004Model> {
 public:
  enum State : std::size_t { theta, theta_dot, alpha, alpha_dot, state_count };
  enum Param : std::size_t {
    arm_inertia,
    pendulum_mass,
    arm_length,
    pendulum_com,
    pendulum_inertia,
    gravity,
    arm_viscous,
    pendulum_viscous,
    torque_constant,
    back_emf_constant,
    motor_resistance,
    gear_ratio,
    motor_efficiency,
    gearbox_efficiency,
    constants_at_output_shaft,
    supply_voltage,
    pwm_full_scale,
    pwm_dead_zone,
    theta_counts_per_turn,
    alpha_counts_per_turn,
    param_count
  };
  enum Disturbance : std::size_t { arm_torque, pendulum_torque, disturbance_count };

  FurutaSeed004Model();

  [[nodiscard]] std::string model_name() const override { return "furuta-seed004"; }
  [[nodiscard]] std::span<const SignalSpec> state_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> input_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> disturbance_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> output_specs() const override;
  [[nodiscard]] std::span<const ParameterSpec> parameter_specs() const override;
  [[nodiscard]] ParameterSet& parameters() override { return params_; }
  [[nodiscard]] const ParameterSet& parameters() const override { return params_; }
  void parameters_changed() override;
  // The MCU-to-motor chain: the command in volts becomes the armature voltage the bridge delivers.
  void condition_inputs(std::span<double> u) const override;
  void outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const override;
  [[nodiscard]] double mechanical_energy(std::span<const double> x) const override;
  [[nodiscard]] std::vector<OperatingPoint> operating_points() const override;

  [[nodiscard]] const GearedMotor& motor() const { return motor_; }
  [[nodiscard]] const PwmBridge& bridge() const { return bridge_; }

  template <class S>
  void rhs(const EvalContext& ctx, const S* x, S* xdot) const {
    // furuta_dynamics.hpp's α is minus this model's: evaluate it at −α, −α̇ and flip the pendulum row.
    const S alpha_h = -x[alpha];
    const S alpha_dot_h = -x[alpha_dot];
    const FurutaTerms<S> t = furuta_terms<S>(inertia_, alpha_h, x[theta_dot], alpha_dot_h);
    const S q1 = motor_.torque<S>(ctx.u[0], x[theta_dot]) + ctx.d[arm_torque] - params_[arm_viscous] * x[theta_dot];
    const S q2 = ctx.d[pendulum_torque] - params_[pendulum_viscous] * x[alpha_dot];
    S theta_ddot, alpha_ddot_h;
    furuta_accelerations<S>(t, q1, S(-q2), false, false, theta_ddot, alpha_ddot_h);
    xdot[theta] = x[theta_dot];
    xdot[theta_dot] = theta_ddot;
    xdot[alpha] = x[alpha_dot];
    xdot[alpha_dot] = -alpha_ddot_h;
  }

 private:
  ParameterSet params_;
  FurutaInertia inertia_;
  GearedMotor motor_;
  PwmBridge bridge_;
};

}  // namespace hilbench
