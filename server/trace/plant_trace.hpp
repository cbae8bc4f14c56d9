#pragma once
// The physics in a VCD as real variables, named as the plant model names its signals: every state
// (the AeroShield's theta_rad, omega_rad_s, ...), input (the motor voltage) and output (thrust_rad_s2,
// a Furuta's torque), the contact/stick-slip mode and the number of guard events (stopper hits, stick-
// slip transitions) so far. Sampled only where the bench already advances the plant (an actuator
// change, a sensor read): sampling anywhere else would add integration break points and change the run.
#include <cstdint>
#include <string>
#include <vector>

#include "plant/plant_simulator.hpp"
#include "vcd_writer.hpp"

namespace hilbench {

class PlantTrace {
 public:
  PlantTrace(VcdWriter& vcd, const std::string& scope, const PlantSimulator& plant);
  void sample(std::int64_t t_ns, const PlantSimulator& plant);

 private:
  VcdWriter& vcd_;
  std::vector<VcdWriter::Id> states_, inputs_, outputs_, modes_;
  VcdWriter::Id events_;
  std::vector<double> outputs_now_;
};

}  // namespace hilbench
