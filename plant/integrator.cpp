#include "integrator.hpp"

#include "cvode_integrator.hpp"
#include "rk4_integrator.hpp"

namespace hilbench {

std::unique_ptr<Integrator> make_integrator(const PlantModel& model, const IntegratorSettings& settings) {
  if (settings.method == IntegratorMethod::rk4) return std::make_unique<Rk4Integrator>(model, settings);
  return std::make_unique<CvodeIntegrator>(model, settings);
}

}  // namespace hilbench
