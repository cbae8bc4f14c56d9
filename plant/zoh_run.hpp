#pragma once
// Offline simulation of an input sequence held for dt each (what `hilbench sim`, `fit` and the benchmark
// run): row k is the state at t_k = k·dt, then input k is held over [t_k, t_k + dt).
#include <vector>

#include "plant_simulator.hpp"

namespace hilbench {

struct ZohTrajectory {
  std::vector<double> t;
  std::vector<std::vector<double>> x;  // x[k] = state at t[k]
};

// `inputs[k]` holds one value per model input.
[[nodiscard]] ZohTrajectory run_zoh(PlantSimulator& sim, const std::vector<std::vector<double>>& inputs, double dt);

}  // namespace hilbench
