#include "sensitivity_plant.hpp"

#include <stdexcept>

#include "autodiff_plant.hpp"

namespace hilbench {

std::string SensitivityPlant::sensitivity_unavailable(const PlantModel& model, std::span<const std::size_t> params) {
  const ParameterSensitivity* s = model.parameter_sensitivity();
  if (s == nullptr) return "the model " + model.model_name() + " provides no parameter sensitivities";
  if (params.size() > static_cast<std::size_t>(kMaxSensitivityDirections) - 1) {
    return std::to_string(params.size()) + " parameters; sensitivities carry at most " + std::to_string(kMaxSensitivityDirections - 1);
  }
  for (std::size_t p : params) {
    if (!s->differentiable(p)) {
      return "the model " + model.model_name() + " does not differentiate " + model.parameter_specs()[p].name +
             " (it enters an event's jump map or the input conditioning)";
    }
  }
  return {};
}

SensitivityPlant::SensitivityPlant(std::unique_ptr<PlantModel> model, std::vector<std::size_t> params)
    : model_(std::move(model)), sensitivity_(model_->parameter_sensitivity()), params_(std::move(params)),
      n_(model_->state_specs().size()) {
  if (const std::string why = sensitivity_unavailable(*model_, params_); !why.empty()) throw std::invalid_argument(why);
  const auto states = model_->state_specs();
  states_.assign(states.begin(), states.end());
  for (const auto& state : states) {
    for (std::size_t p : params_) {
      const ParameterSpec& spec = model_->parameter_specs()[p];
      states_.push_back({"d_" + state.name + "/d_" + spec.name, state.unit + "/" + spec.unit, "sensitivity of " + state.name + " to " + spec.name});
    }
  }
  sensitivity_->seed_parameters(params_);
}

void SensitivityPlant::parameters_changed() {
  model_->parameters_changed();
  sensitivity_->seed_parameters(params_);
}

void SensitivityPlant::derivatives(const EvalContext& ctx, std::span<const double> x, std::span<double> xdot) const {
  // The state's part is the model's right-hand side to the bit (sensitivity_rhs()), so that the run is
  // the plain run exactly; computing it once more in double would cost a fifth of the run.
  sensitivity_->sensitivity_rhs(ctx, x.first(n_), x.subspan(n_), xdot.first(n_), xdot.subspan(n_));
}

void SensitivityPlant::jacobian(const EvalContext&, std::span<const double>, std::span<double>) const {
  throw std::logic_error("SensitivityPlant: integrate it with RK4 (an implicit method would need second derivatives of the model)");
}

bool SensitivityPlant::event(std::size_t guard, bool located, EvalContext& ctx, std::span<double> x, std::span<int> mode) const {
  const std::vector<double> x_minus(x.begin(), x.begin() + static_cast<long>(n_));
  const std::vector<int> mode_before(mode.begin(), mode.end());
  if (!(located ? model_->on_located_event(guard, ctx, x.first(n_), mode) : model_->on_event(guard, ctx, x.first(n_), mode))) return false;
  const EvalContext before{ctx.t, ctx.u, ctx.d, mode_before};
  const EvalContext after{ctx.t, ctx.u, ctx.d, mode};
  jump_sensitivities(*model_, *sensitivity_, guard, located, before, x_minus, after, x.first(n_), params_, x.subspan(n_));
  return true;
}

}  // namespace hilbench
