#pragma once
// The Michigan rotary (Furuta) pendulum of seed 000 (docs/reference/seed_000.md): the full nonlinear two-link
// model (furuta_dynamics.hpp) with the product of inertia, direction-dependent arm friction and pendulum
// friction with stick–slip (furuta_joint_friction.hpp), and the actuator chain of the report:
//
//   v_cmd ── clamp ±command_limit ── current driver I = Ka·v ── limited by back-EMF against the supply ── τ = Kt·I
//
// The driver is a current source while it has voltage to spare: it needs V = Kb·θ̇ + Rm·I, and once
// |V| would exceed the supply it can only apply ±V_supply, so I = (±V_supply − Kb·θ̇)/Rm (seed §1.8). The
// report's code picks the supply sign from v_cmd; this uses the sign of the voltage needed, which is the
// same whenever back-EMF has not reversed it (|θ̇| < V_supply/Kb = 600 rad/s) and keeps I continuous.
//
// State [θ, θ̇, α, α̇] as in the report, α = 0 upright. Sensors are the two encoders; the outputs are
// their shaft angles in radians, and furuta_encoder.hpp turns them into counts.
#include <array>

#include "../autodiff_plant.hpp"
#include "furuta_dynamics.hpp"
#include "furuta_joint_friction.hpp"

namespace hilbench {

class FurutaSeed000Model final : public AutoDiffPlant<FurutaSeed000Model> {
 public:
  enum State : std::size_t { theta, theta_dot, alpha, alpha_dot, state_count };
  enum Param : std::size_t {
    arm_inertia,
    pendulum_mass,
    arm_length,
    pendulum_com,
    pendulum_ixx,
    pendulum_iyy,
    pendulum_izz,
    pendulum_ixz,
    gravity,
    arm_viscous_forward,
    arm_viscous_reverse,
    arm_coulomb_forward,
    arm_coulomb_reverse,
    pendulum_viscous,
    pendulum_coulomb,
    static_ratio,
    driver_gain,
    torque_constant,
    back_emf_constant,
    motor_resistance,
    supply_voltage,
    command_limit,
    theta_counts_per_turn,
    alpha_counts_per_turn,
    param_count
  };
  enum Joint : std::size_t { arm_joint, pendulum_joint, joint_count };
  // Per joint: speed reaches zero while slipping; holding torque reaches the forward / reverse break-away.
  enum Guard : std::size_t { arm_stop, arm_break_forward, arm_break_reverse,
                             pendulum_stop, pendulum_break_forward, pendulum_break_reverse, guard_count };
  enum Disturbance : std::size_t { arm_torque, pendulum_torque, disturbance_count };

  FurutaSeed000Model();

  [[nodiscard]] std::string model_name() const override { return "furuta-seed000"; }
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
  [[nodiscard]] const JointFriction& friction(Joint j) const { return friction_[j]; }

  // Motor current for a (conditioned) command and arm speed: the driver's current, limited by supply.
  template <class S>
  S motor_current(double v_cmd, const S& arm_speed) const {
    const ParameterSet& p = params_;
    const double i_cmd = p[driver_gain] * v_cmd;
    const S needed = p[back_emf_constant] * arm_speed + p[motor_resistance] * i_cmd;
    if (needed > p[supply_voltage]) return (p[supply_voltage] - p[back_emf_constant] * arm_speed) / p[motor_resistance];
    if (needed < -p[supply_voltage]) return (-p[supply_voltage] - p[back_emf_constant] * arm_speed) / p[motor_resistance];
    return S(i_cmd);
  }

  template <class S>
  void rhs(const EvalContext& ctx, const S* x, S* xdot) const {
    const int arm_mode = ctx.mode.empty() ? joint_smooth : ctx.mode[arm_joint];
    const int pendulum_mode = ctx.mode.empty() ? joint_smooth : ctx.mode[pendulum_joint];
    const FurutaTerms<S> t = furuta_terms<S>(inertia_, x[alpha], x[theta_dot], x[alpha_dot]);
    const S q1 = generalised_arm_torque<S>(ctx, x[theta_dot]) + friction_[arm_joint].torque<S>(arm_mode, x[theta_dot]);
    const S q2 = S(ctx.d[pendulum_torque]) + friction_[pendulum_joint].torque<S>(pendulum_mode, x[alpha_dot]);
    xdot[theta] = x[theta_dot];
    xdot[alpha] = x[alpha_dot];
    furuta_accelerations<S>(t, q1, q2, arm_mode == joint_stuck, pendulum_mode == joint_stuck, xdot[theta_dot],
                            xdot[alpha_dot]);
  }

 private:
  // Motor plus external torque on the arm: the torques the report calls external.
  template <class S>
  S generalised_arm_torque(const EvalContext& ctx, const S& arm_speed) const {
    return params_[torque_constant] * motor_current<S>(ctx.u[0], arm_speed) + ctx.d[arm_torque];
  }
  // Friction torque that would hold `joint` at rest now, the other joint in its current mode.
  // holding_torque_of bound to one evaluation context, as furuta_stick_slip.hpp takes it.
  [[nodiscard]] auto holding_for(const EvalContext& ctx) const;
  [[nodiscard]] double holding_torque_of(Joint joint, const EvalContext& ctx, std::span<const double> x,
                                         std::span<const int> mode) const;

  ParameterSet params_;
  FurutaInertia inertia_;
  std::array<JointFriction, joint_count> friction_;
};

}  // namespace hilbench
