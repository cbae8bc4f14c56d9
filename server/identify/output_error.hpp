#pragma once
// The output-error simulation of identification: the plant, started at rest (the first sample's measured
// positions), is driven by the recorded input alone and never corrected by the measurements, so a
// parameter set is judged by how well it predicts the whole run (a twin), not the next sample.
#include <memory>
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

 private:
  void apply(const std::vector<double>& values);
  std::vector<std::vector<double>> run(const IdentExperiment& e);

  std::unique_ptr<PlantSimulator> sim_;
  std::vector<IdentExperiment> experiments_;
  std::vector<std::size_t> params_;
  std::vector<std::vector<double>> weights_;  // [experiment][channel]: 1 / spread of the measurement
  std::vector<double> rest_;
  std::size_t count_ = 0;
  std::size_t simulations_ = 0;
};

}  // namespace hilbench
