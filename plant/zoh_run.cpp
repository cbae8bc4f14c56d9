#include "zoh_run.hpp"

namespace hilbench {

ZohTrajectory run_zoh(PlantSimulator& sim, const std::vector<std::vector<double>>& inputs, double dt) {
  ZohTrajectory out;
  out.t.reserve(inputs.size());
  out.x.reserve(inputs.size());
  const double t0 = sim.time();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    // Times from the index, not by accumulation, so that long runs do not drift.
    const double tk = t0 + static_cast<double>(k) * dt;
    sim.advance_to(tk);
    out.t.push_back(tk);
    out.x.emplace_back(sim.state().begin(), sim.state().end());
    sim.set_inputs(inputs[k]);
  }
  return out;
}

}  // namespace hilbench
