#pragma once
#include <cmath>
#include <map>
#include <ostream>
#include <memory>
#include <string>

#include "plant/plant_definition.hpp"
#include "plant/plant_simulator.hpp"

namespace hilbench {
inline void PrintTo(IntegratorMethod m, std::ostream* os) { *os << integrator_method_name(m); }
}  // namespace hilbench

namespace hilbench::test {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The shipped AeroShield preset with some parameters changed and the integrator chosen by the test.
inline std::unique_ptr<PlantSimulator> make_aeroshield(const std::map<std::string, double>& overrides = {},
                                                      IntegratorSettings settings = {}) {
  PlantDefinition def = load_plant("aeroshield");
  for (const auto& [name, value] : overrides) def.model->parameters().set(name, value);
  def.model->parameters_changed();
  return std::make_unique<PlantSimulator>(std::move(def.model), settings);
}

inline IntegratorSettings tight_cvode() {
  IntegratorSettings s;
  s.rtol = 1e-12;
  s.atol = 1e-14;
  s.max_step_s = 1e-3;
  return s;
}

inline const std::map<std::string, double> kFrictionless{
    {"viscous_c", 0.0}, {"coulomb_f", 0.0}, {"sticky_ks", 0.0}, {"air_ka", 0.0}};

}  // namespace hilbench::test
