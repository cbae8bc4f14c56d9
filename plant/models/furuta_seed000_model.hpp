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
//
// Parameter sensitivities (identify's exact Jacobian): the equations and guards read their parameters
// through FurutaSeed000Coefficients<T>, double for simulation and a seeded autodiff scalar for ∂f/∂p. A
// joint's speed reaching zero is a located event whose jump zeroes that speed (its sensitivity too, plus
// the instant's own: parameter_sensitivity.hpp) and switches the mode, so the other joint's acceleration
// changes there; while a joint is stuck its speed's sensitivity stays zero; a break-away is located on the
// holding-torque margin, differentiated through the same templated holding torque. The command limit
// (an input clamp) and the encoder resolutions (sensors, not dynamics) are not differentiated.
#include <array>

#include "../autodiff_plant.hpp"
#include "furuta_dynamics.hpp"
#include "furuta_joint_friction.hpp"

namespace hilbench {

template <class T>
struct FurutaSeed000Coefficients {
  BasicFurutaInertia<T> inertia;
  std::array<BasicJointFriction<T>, 2> friction;  // arm, pendulum
  T driver_gain, torque_constant, back_emf_constant, motor_resistance, supply_voltage;
};

class FurutaSeed000Model final : public AutoDiffPlant<FurutaSeed000Model>, public AutoDiffSensitivity<FurutaSeed000Model, FurutaSeed000Coefficients> {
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

  [[nodiscard]] const FurutaInertia& inertia() const { return k_.inertia; }
  [[nodiscard]] const JointFriction& friction(Joint j) const { return k_.friction[j]; }
  [[nodiscard]] const ParameterSensitivity* parameter_sensitivity() const override { return this; }
  [[nodiscard]] ParameterSensitivity* parameter_sensitivity() override { return this; }

  // ParameterSensitivity
  [[nodiscard]] bool differentiable(std::size_t index) const override;
  void jump_tangent(std::size_t guard, const EvalContext& before, std::span<const double> x_minus, const EvalContext& after,
                    std::span<double> v, std::size_t m) const override;

  // Motor current for a (conditioned) command and arm speed: the driver's current, limited by supply.
  template <class S>
  S motor_current(double v_cmd, const S& arm_speed) const {
    return motor_current_with<S>(k_, v_cmd, arm_speed);
  }

  template <class S>
  void rhs(const EvalContext& ctx, const S* x, S* xdot) const {
    rhs_with<S>(k_, ctx, x, xdot);
  }

  // AutoDiffSensitivity's hooks (autodiff_plant.hpp).
  template <class T, class Value>
  FurutaSeed000Coefficients<T> coefficients_of(Value value) const {
    FurutaSeed000Coefficients<T> k;
    k.inertia = {value(arm_inertia),  value(pendulum_mass), value(arm_length),   value(pendulum_com), value(pendulum_ixx),
                 value(pendulum_iyy), value(pendulum_izz),  value(pendulum_ixz), value(gravity)};
    k.friction[arm_joint] = {value(arm_coulomb_forward), value(arm_coulomb_reverse), value(arm_viscous_forward),
                             value(arm_viscous_reverse), value(static_ratio)};
    k.friction[pendulum_joint] = {value(pendulum_coulomb), value(pendulum_coulomb), value(pendulum_viscous), value(pendulum_viscous),
                                  value(static_ratio)};
    k.driver_gain = value(driver_gain);
    k.torque_constant = value(torque_constant);
    k.back_emf_constant = value(back_emf_constant);
    k.motor_resistance = value(motor_resistance);
    k.supply_voltage = value(supply_voltage);
    return k;
  }

  template <class S, class T>
  void rhs_with(const FurutaSeed000Coefficients<T>& k, const EvalContext& ctx, const S* x, S* xdot) const {
    const int arm_mode = ctx.mode.empty() ? joint_smooth : ctx.mode[arm_joint];
    const int pendulum_mode = ctx.mode.empty() ? joint_smooth : ctx.mode[pendulum_joint];
    const FurutaTerms<S> t = furuta_terms<S>(k.inertia, x[alpha], x[theta_dot], x[alpha_dot]);
    const S q1 = generalised_arm_torque<S>(k, ctx, x[theta_dot]) + k.friction[arm_joint].template torque<S>(arm_mode, x[theta_dot]);
    const S q2 = S(ctx.d[pendulum_torque]) + k.friction[pendulum_joint].template torque<S>(pendulum_mode, x[alpha_dot]);
    xdot[theta] = x[theta_dot];
    xdot[alpha] = x[alpha_dot];
    furuta_accelerations<S>(t, q1, q2, arm_mode == joint_stuck, pendulum_mode == joint_stuck, xdot[theta_dot],
                            xdot[alpha_dot]);
  }

  // The guards of furuta_stick_slip.hpp, as one templated value.
  template <class S, class T>
  S guard_with(const FurutaSeed000Coefficients<T>& k, std::size_t guard, const EvalContext& ctx, const S* x) const {
    const auto joint = static_cast<Joint>(guard / 3);
    const int mode = ctx.mode[joint];
    const S& speed = x[speed_state(joint)];
    if (guard % 3 == 0) return mode == joint_forward ? speed : mode == joint_reverse ? S(-speed) : S(1.0);
    if (mode != joint_stuck) return S(1.0);
    const S holding = holding_with<S>(k, joint, ctx, x, ctx.mode);
    return guard % 3 == 1 ? k.friction[joint].forward_break_margin(holding) : k.friction[joint].reverse_break_margin(holding);
  }

 private:
  static constexpr std::size_t speed_state(Joint joint) { return joint == arm_joint ? theta_dot : alpha_dot; }

  template <class S, class T>
  static S motor_current_with(const FurutaSeed000Coefficients<T>& k, double v_cmd, const S& arm_speed) {
    const T i_cmd = k.driver_gain * v_cmd;
    const S needed = k.back_emf_constant * arm_speed + k.motor_resistance * i_cmd;
    if (needed > k.supply_voltage) return (k.supply_voltage - k.back_emf_constant * arm_speed) / k.motor_resistance;
    if (needed < -k.supply_voltage) return (-k.supply_voltage - k.back_emf_constant * arm_speed) / k.motor_resistance;
    return S(i_cmd);
  }
  // Motor plus external torque on the arm: the torques the report calls external.
  template <class S, class T>
  static S generalised_arm_torque(const FurutaSeed000Coefficients<T>& k, const EvalContext& ctx, const S& arm_speed) {
    return k.torque_constant * motor_current_with<S>(k, ctx.u[0], arm_speed) + ctx.d[arm_torque];
  }
  // Friction torque that would hold `joint` at rest now, the other joint in its mode in `mode`.
  template <class S, class T>
  S holding_with(const FurutaSeed000Coefficients<T>& k, Joint joint, const EvalContext& ctx, const S* x, std::span<const int> mode) const {
    std::array<S, state_count> at_rest{x[theta], x[theta_dot], x[alpha], x[alpha_dot]};
    at_rest[speed_state(joint)] = S(0.0);
    const int arm_mode = joint == arm_joint ? joint_stuck : mode[arm_joint];
    const int pendulum_mode = joint == pendulum_joint ? joint_stuck : mode[pendulum_joint];
    const auto t = furuta_terms<S>(k.inertia, at_rest[alpha], at_rest[theta_dot], at_rest[alpha_dot]);
    const S q1 = generalised_arm_torque<S>(k, ctx, at_rest[theta_dot]) + k.friction[arm_joint].template torque<S>(arm_mode, at_rest[theta_dot]);
    const S q2 = S(ctx.d[pendulum_torque]) + k.friction[pendulum_joint].template torque<S>(pendulum_mode, at_rest[alpha_dot]);
    S theta_ddot(0.0), alpha_ddot(0.0);
    furuta_accelerations<S>(t, q1, q2, arm_mode == joint_stuck, pendulum_mode == joint_stuck, theta_ddot, alpha_ddot);
    return holding_torque<S>(t, joint == arm_joint, joint == arm_joint ? q1 : q2, theta_ddot, alpha_ddot);
  }
  // holding_with bound to one evaluation context, as furuta_stick_slip.hpp takes it.
  [[nodiscard]] auto holding_for(const EvalContext& ctx) const;

  ParameterSet params_;
  FurutaSeed000Coefficients<double> k_{};
};

}  // namespace hilbench
