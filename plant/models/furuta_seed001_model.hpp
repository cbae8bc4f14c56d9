#pragma once
// The ME552 rotary (Furuta) pendulum of seed 001 (docs/reference/seed_001.md): the corrected two-link model
// (§1.5 α-form, the same equations as furuta_dynamics.hpp), Coulomb + viscous friction with stiction at
// both joints (furuta_joint_friction.hpp), and the report's actuator chain (§1.7):
//
//   v_cmd ── clamp ±command_limit ── current amplifier I = Ka·v ── clamp ±current_limit ── τ = Kt·I
//
// The report models the servo amplifier as a pure transconductance (≈2.5 kHz bandwidth, current out for
// a voltage reference), so back-EMF and inductance do not enter the torque; Ka is not given anywhere, so
// it is a parameter, and so are the two saturations the report does not state.
//
// The pendulum inertias are named by physical axis (at the pendulum's centre of mass), because the
// report's table and derivation label the axes differently (§1.5 "axis-label trap"):
//   swing  — about the pivot axis along the arm (table I_2,B_X), so C3 = m2 l21² + J_swing
//   transverse — perpendicular to rod and arm (table I_2,B_Y)
//   rod    — about the rod (table I_2,B_Z): the inertia the arm sees with the pendulum upright
// The arm's inertia about the motor axis is I_1z + m1 l11² + J_m (the report's C1 without the pendulum).
//
// State [θ, θ̇, α, α̇] and signal names as furuta-seed000, α = 0 upright, so one host LQR serves both.
#include <array>

#include "../autodiff_plant.hpp"
#include "furuta_dynamics.hpp"
#include "furuta_joint_friction.hpp"

namespace hilbench {

class FurutaSeed001Model final : public AutoDiffPlant<FurutaSeed001Model> {
 public:
  enum State : std::size_t { theta, theta_dot, alpha, alpha_dot, state_count };
  enum Param : std::size_t {
    arm_inertia,
    arm_mass,
    arm_com,
    motor_inertia,
    pendulum_mass,
    arm_length,
    pendulum_com,
    pendulum_swing_inertia,
    pendulum_transverse_inertia,
    pendulum_rod_inertia,
    pendulum_product_inertia,
    gravity,
    arm_viscous,
    arm_coulomb,
    pendulum_viscous,
    pendulum_coulomb,
    static_ratio,
    driver_gain,
    torque_constant,
    command_limit,
    current_limit,
    theta_counts_per_turn,
    alpha_counts_per_turn,
    param_count
  };
  enum Joint : std::size_t { arm_joint, pendulum_joint, joint_count };
  enum Guard : std::size_t { arm_stop, arm_break_forward, arm_break_reverse,
                             pendulum_stop, pendulum_break_forward, pendulum_break_reverse, guard_count };
  enum Disturbance : std::size_t { arm_torque, pendulum_torque, disturbance_count };

  FurutaSeed001Model();

  [[nodiscard]] std::string model_name() const override { return "furuta-seed001"; }
  [[nodiscard]] std::span<const SignalSpec> state_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> input_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> disturbance_specs() const override;
  [[nodiscard]] std::span<const SignalSpec> output_specs() const override;
  [[nodiscard]] std::span<const ParameterSpec> parameter_specs() const override;
  [[nodiscard]] ParameterSet& parameters() override { return params_; }
  [[nodiscard]] const ParameterSet& parameters() const override { return params_; }
  void parameters_changed() override;
  [[nodiscard]] std::vector<int> initial_mode() const override { return {joint_stuck, joint_stuck}; }
  void condition_inputs(std::span<double> u) const override;

  [[nodiscard]] std::span<const GuardSpec> guard_specs() const override;
  void guards(const EvalContext& ctx, std::span<const double> x, std::span<double> g) const override;
  bool on_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const override;
  void on_state_edited(std::span<double> x, std::span<int> mode) const override;
  void outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const override;
  [[nodiscard]] double mechanical_energy(std::span<const double> x) const override;
  [[nodiscard]] std::vector<OperatingPoint> operating_points() const override;

  [[nodiscard]] const FurutaInertia& inertia() const { return inertia_; }

  // Amplifier current for a (conditioned) command: a pure gain, then its current limit.
  [[nodiscard]] double motor_current(double v_cmd) const;

  template <class S>
  void rhs(const EvalContext& ctx, const S* x, S* xdot) const {
    const int arm_mode = ctx.mode.empty() ? joint_smooth : ctx.mode[arm_joint];
    const int pendulum_mode = ctx.mode.empty() ? joint_smooth : ctx.mode[pendulum_joint];
    const FurutaTerms<S> t = furuta_terms<S>(inertia_, x[alpha], x[theta_dot], x[alpha_dot]);
    const S q1 = S(external_arm_torque(ctx)) + friction_[arm_joint].torque<S>(arm_mode, x[theta_dot]);
    const S q2 = S(ctx.d[pendulum_torque]) + friction_[pendulum_joint].torque<S>(pendulum_mode, x[alpha_dot]);
    xdot[theta] = x[theta_dot];
    xdot[alpha] = x[alpha_dot];
    furuta_accelerations<S>(t, q1, q2, arm_mode == joint_stuck, pendulum_mode == joint_stuck, xdot[theta_dot],
                            xdot[alpha_dot]);
  }

 private:
  // Motor plus external torque on the arm (the current amplifier makes it independent of the state).
  [[nodiscard]] double external_arm_torque(const EvalContext& ctx) const {
    return params_[torque_constant] * motor_current(ctx.u[0]) + ctx.d[arm_torque];
  }
  // holding_torque_of bound to one evaluation context, as furuta_stick_slip.hpp takes it.
  [[nodiscard]] auto holding_for(const EvalContext& ctx) const;
  [[nodiscard]] double holding_torque_of(Joint joint, const EvalContext& ctx, std::span<const double> x,
                                         std::span<const int> mode) const;

  ParameterSet params_;
  FurutaInertia inertia_;
  std::array<JointFriction, joint_count> friction_;
};

}  // namespace hilbench
