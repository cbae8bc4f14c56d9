#include "plant_trace.hpp"

#include <numeric>

namespace hilbench {

PlantTrace::PlantTrace(VcdWriter& vcd, const std::string& scope, const PlantSimulator& plant) : vcd_(vcd) {
  const PlantModel& m = plant.model();
  for (const SignalSpec& s : m.state_specs()) states_.push_back(vcd.add_real(scope, s.name));
  for (const SignalSpec& s : m.input_specs()) inputs_.push_back(vcd.add_real(scope, s.name));
  for (const SignalSpec& s : m.output_specs()) outputs_.push_back(vcd.add_real(scope, s.name));
  for (std::size_t i = 0; i < plant.mode().size(); ++i) modes_.push_back(vcd.add_wire(scope, "mode" + std::to_string(i), 8));
  events_ = vcd.add_wire(scope, "guard_events", 32);
}

void PlantTrace::sample(std::int64_t t_ns, const PlantSimulator& plant) {
  const auto x = plant.state();
  for (std::size_t i = 0; i < states_.size() && i < x.size(); ++i) vcd_.set_real(states_[i], t_ns, x[i]);
  const auto u = plant.inputs();
  for (std::size_t i = 0; i < inputs_.size() && i < u.size(); ++i) vcd_.set_real(inputs_[i], t_ns, u[i]);
  const std::vector<double> y = plant.outputs();
  for (std::size_t i = 0; i < outputs_.size() && i < y.size(); ++i) vcd_.set_real(outputs_[i], t_ns, y[i]);
  const auto mode = plant.mode();
  for (std::size_t i = 0; i < modes_.size() && i < mode.size(); ++i) vcd_.set(modes_[i], t_ns, static_cast<std::uint8_t>(mode[i]));
  const auto& counts = plant.event_counts();
  vcd_.set(events_, t_ns, std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}) & 0xFFFFFFFFu);
}

}  // namespace hilbench
