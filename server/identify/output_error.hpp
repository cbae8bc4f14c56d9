#pragma once
// The output-error simulation of identification: the plant, started at rest (the first sample's measured
// positions), is driven by the recorded input alone and never corrected by the measurements, so a
// parameter set is judged by how well it predicts the whole run (a twin), not the next sample.
//
// The Jacobian of the residuals comes from forward sensitivities where the model provides them
// (plant/sensitivity_plant.hpp): the same run with ∂x/∂p carried alongside, by the same RK4 steps, so it
// is the derivative of exactly the residuals minimised (events aside, whose instants move by the
// continuous τ_p). Elsewhere (an adaptive integrator, an output channel, a parameter the model does not
// differentiate) the fit takes central differences, and sensitivity_note() says why.
#include <memory>
#include <string>
#include <vector>

#include "ident_experiment.hpp"
#include "plant/plant_definition.hpp"
#include "plant/plant_simulator.hpp"

namespace hilbench {

class OutputErrorProblem {
 public:
  // `params`: indices in the model's schema of the parameters being fitted.
  OutputErrorProblem(const PlantDefinition& plant, std::vector<IdentExperiment> experiments, std::vector<std::size_t> params);

  // Simulates every experiment at `values` (one per fitted parameter) and returns the weighted
  // residuals (simulated − measured) / spread of the channel, experiments and channels concatenated.
  // Throws ConfigError if the simulation fails (a value the integrator cannot handle).
  [[nodiscard]] std::vector<double> residuals(const std::vector<double>& values);
  // Simulated channels [experiment][channel][sample] at `values`, samples 0 .. score_end of each.
  [[nodiscard]] std::vector<std::vector<std::vector<double>>> simulate(const std::vector<double>& values);
  [[nodiscard]] std::size_t residual_count() const { return count_; }
  [[nodiscard]] const std::vector<IdentExperiment>& experiments() const { return experiments_; }
  [[nodiscard]] std::size_t simulations() const { return simulations_; }

  // Whether residual_jacobian() is available: the model carries sensitivities for every fitted
  // parameter, the plant integrates with RK4, and every measured channel is a state.
  [[nodiscard]] bool has_sensitivities() const { return sensitivity_sim_ != nullptr; }
  // Why not, when it is not ("" when it is).
  [[nodiscard]] const std::string& sensitivity_note() const { return sensitivity_note_; }
  // Drops the sensitivities (the fit then takes central differences); `why` becomes sensitivity_note().
  void drop_sensitivities(std::string why);
  // ∂residuals/∂values (the parameters' own units), row-major residual_count() × values.size(), from one
  // run of the sensitivity plant. Requires has_sensitivities(); ConfigError if the simulation diverges.
  [[nodiscard]] std::vector<double> residual_jacobian(const std::vector<double>& values);
  [[nodiscard]] std::size_t sensitivity_simulations() const { return sensitivity_simulations_; }

 private:
  void apply(const std::vector<double>& values);
  std::vector<std::vector<double>> run(const IdentExperiment& e);
  // Drives `sim` through experiment e from rest, calling sample(k) at each sample instant k < score_end.
  template <class Sample>
  void drive(PlantSimulator& sim, const IdentExperiment& e, std::size_t states, Sample sample);

  std::unique_ptr<PlantSimulator> sim_;
  std::unique_ptr<PlantSimulator> sensitivity_sim_;  // null: central differences
  std::string sensitivity_note_;
  std::size_t sensitivity_simulations_ = 0;
  std::vector<IdentExperiment> experiments_;
  std::vector<std::size_t> params_;
  std::vector<std::vector<double>> weights_;  // [experiment][channel]: 1 / spread of the measurement
  std::vector<double> rest_;
  std::size_t count_ = 0;
  std::size_t simulations_ = 0;
};

}  // namespace hilbench
