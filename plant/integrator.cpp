#include "integrator.hpp"

#include "arkode_integrator.hpp"
#include "cvode_integrator.hpp"
#include "rk4_integrator.hpp"

namespace hilbench {

std::unique_ptr<Integrator> make_integrator(const PlantModel& model, const IntegratorSettings& settings) {
  switch (settings.method) {
    case IntegratorMethod::rk4: return std::make_unique<Rk4Integrator>(model, settings);
    case IntegratorMethod::arkode: return std::make_unique<ArkodeIntegrator>(model, settings);
    case IntegratorMethod::cvode: break;
  }
  return std::make_unique<CvodeIntegrator>(model, settings);
}

}  // namespace hilbench
