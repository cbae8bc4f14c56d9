#pragma once
// A plant carried together with its parameter sensitivities: its state is the model's state x followed by
// s = ∂x/∂p (n × np, row-major: s[i·np + j] = ∂x_i/∂p_j), its right-hand side [f; f_x s + f_p], its events
// the model's, with the sensitivities' jump (parameter_sensitivity.hpp). Run by the same PlantSimulator and
// RK4 integrator as the model alone, so the model's part of the state is bit for bit the plain run's (its
// derivatives are the value part of the autodiff evaluation, the same operations) and the sensitivity part is the
// derivative of that discrete run: RK4 applied to the variational equations is the derivative of RK4
// applied to the model, and its dense output (linear in the stages) likewise. Only events differ: their
// instant, which RK4 bisects to 1e-10 s, moves with the parameters by the continuous τ_p.
//
// Explicit fixed-step integration only (RK4): an adaptive method would choose its steps from the
// augmented state's error estimate, other steps than the run whose cost is minimised, and CVODE's Newton
// solver would need the augmented system's Jacobian (second derivatives of f); jacobian() says so.
#include <memory>
#include <string>
#include <vector>

#include "parameter_sensitivity.hpp"
#include "plant_model.hpp"

namespace hilbench {

class SensitivityPlant final : public PlantModel {
 public:
  // `params`: schema indices of the parameters, each differentiable() by the model's sensitivity.
  // std::invalid_argument naming the reason otherwise (sensitivity_unavailable() says it beforehand).
  SensitivityPlant(std::unique_ptr<PlantModel> model, std::vector<std::size_t> params);

  // Why `model` cannot carry sensitivities with respect to `params`; empty if it can.
  [[nodiscard]] static std::string sensitivity_unavailable(const PlantModel& model, std::span<const std::size_t> params);

  [[nodiscard]] std::size_t model_states() const { return n_; }
  [[nodiscard]] const PlantModel& inner() const { return *model_; }

  [[nodiscard]] std::string model_name() const override { return model_->model_name(); }
  [[nodiscard]] std::span<const SignalSpec> state_specs() const override { return states_; }
  [[nodiscard]] std::span<const SignalSpec> input_specs() const override { return model_->input_specs(); }
  [[nodiscard]] std::span<const SignalSpec> disturbance_specs() const override { return model_->disturbance_specs(); }
  [[nodiscard]] std::span<const SignalSpec> output_specs() const override { return model_->output_specs(); }
  [[nodiscard]] std::span<const ParameterSpec> parameter_specs() const override { return model_->parameter_specs(); }
  [[nodiscard]] ParameterSet& parameters() override { return model_->parameters(); }
  [[nodiscard]] const ParameterSet& parameters() const override { return model_->parameters(); }
  void parameters_changed() override;
  [[nodiscard]] std::vector<int> initial_mode() const override { return model_->initial_mode(); }
  void condition_inputs(std::span<double> u) const override { model_->condition_inputs(u); }

  void derivatives(const EvalContext& ctx, std::span<const double> x, std::span<double> xdot) const override;
  // Throws std::logic_error: see the header comment.
  void jacobian(const EvalContext& ctx, std::span<const double> x, std::span<double> jac) const override;

  [[nodiscard]] std::span<const GuardSpec> guard_specs() const override { return model_->guard_specs(); }
  void guards(const EvalContext& ctx, std::span<const double> x, std::span<double> g) const override {
    model_->guards(ctx, x.first(n_), g);
  }
  bool on_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const override {
    return event(guard, false, ctx, x, mode);
  }
  bool on_located_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const override {
    return event(guard, true, ctx, x, mode);
  }
  // The model's edit of its state; the sensitivities are the caller's (reset() starts them at zero:
  // a start measured from the data does not depend on the parameters).
  void on_state_edited(std::span<double> x, std::span<int> mode) const override { model_->on_state_edited(x.first(n_), mode); }
  void outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const override {
    model_->outputs(ctx, x.first(n_), y);
  }
  [[nodiscard]] double mechanical_energy(std::span<const double> x) const override { return model_->mechanical_energy(x.first(n_)); }

 private:
  bool event(std::size_t guard, bool located, EvalContext& ctx, std::span<double> x, std::span<int> mode) const;

  std::unique_ptr<PlantModel> model_;
  ParameterSensitivity* sensitivity_;
  std::vector<std::size_t> params_;
  std::size_t n_;
  std::vector<SignalSpec> states_;
};

}  // namespace hilbench
