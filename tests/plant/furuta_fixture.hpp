#pragma once
// The shipped furuta-seed000 preset with some parameters changed, and the report's LQR run.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "plant/plant_definition.hpp"
#include "plant/plant_simulator.hpp"

namespace hilbench::test {

inline std::unique_ptr<PlantSimulator> make_furuta(const std::map<std::string, double>& overrides = {},
                                                   std::optional<IntegratorSettings> settings = std::nullopt) {
  PlantDefinition def = load_plant("furuta-seed000");
  for (const auto& [name, value] : overrides) def.model->parameters().set(name, value);
  def.model->parameters_changed();
  return std::make_unique<PlantSimulator>(std::move(def.model), settings.value_or(def.integrator));
}

// "Friction off" as the report's frictionOn = false: Coulomb levels zero, viscous damping kept.
inline const std::map<std::string, double> kNoCoulomb{
    {"arm_coulomb_forward_nm", 0.0}, {"arm_coulomb_reverse_nm", 0.0}, {"pendulum_coulomb_nm", 0.0}};

// The report's gains (docs/reference/seed_000.md §4.1), designed on torque and applied as volts.
inline const std::vector<double> kReportK{-1.2910, -2.9161, -66.3961, -8.4496};

struct ClosedLoopRun {
  std::vector<double> t, theta, alpha, v;
};

// u = −K x sampled every `period` s and held (zero-order hold) as the command voltage, from x0.
inline ClosedLoopRun run_state_feedback(PlantSimulator& sim, const std::vector<double>& k, std::vector<double> x0,
                                        double period, double duration) {
  sim.reset(0.0, x0);
  ClosedLoopRun run;
  const int steps = static_cast<int>(duration / period + 0.5);
  for (int i = 0; i <= steps; ++i) {
    const auto x = sim.state();
    double u = 0.0;
    for (std::size_t j = 0; j < k.size(); ++j) u -= k[j] * x[j];
    run.t.push_back(sim.time());
    run.theta.push_back(x[0]);
    run.alpha.push_back(x[2]);
    run.v.push_back(u);
    if (i == steps) break;
    sim.set_inputs(std::vector<double>{u});
    sim.advance_to((i + 1) * period);
  }
  return run;
}

}  // namespace hilbench::test
