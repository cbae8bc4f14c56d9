// hilbench linearize: a plant's linear model about a named operating point, as JSON.
#include <iostream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "linearized_plant.hpp"
#include "plant/analysis/analysis_json.hpp"
#include "plant/analysis/linearization.hpp"
#include "plant/analysis/operating_point_lookup.hpp"
#include "plant/plant_definition.hpp"

namespace hilbench {
namespace {

int run_linearize(const cli::ParsedOptions& options) {
  const LinearizedPlant linearized = linearize_from_options(options);
  const PlantDefinition& plant = linearized.plant;
  const PlantModel& model = *plant.model;
  const OperatingPoint& point = linearized.point;
  const LinearModel& lin = linearized.linear;

  nlohmann::json out = {{"plant", plant.name}, {"model", model.model_name()},
                        {"operating_point", operating_point_json(model, point)},
                        {"equilibrium_residual", equilibrium_residual(model, point)}};
  out.update(linear_model_json(lin));
  std::cout << out.dump(2) << "\n";
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "linearize",
    .summary = "linearise a plant about a named operating point (JSON: states, A, B, C, D, poles)",
    .required = {"plant"},
    .description =
        "Prints JSON {plant, model, operating_point, equilibrium_residual, states, inputs, outputs, A, B, C, D,\n"
        "poles}: dx/dt = A x + B u, y = C x + D u in deviations from the point, matrices as arrays of rows,\n"
        "poles (eigenvalues of A) as {re, im} sorted by real part. A is the model's exact Jacobian; B, C, D\n"
        "are central differences. Points are model-defined (furuta-seed000: upright, hanging; aeroshield:\n"
        "hanging); friction that is not smooth at rest is linearised as the model's source did (seed 000:\n"
        "Coulomb dropped, forward/reverse arm damping averaged). --input picks the input columns among the\n"
        "model's inputs and disturbances, e.g. arm_torque_nm to linearise about motor torque as seed 000 does.",
    .options = {{"plant", "NAME", "preset name or path to a plant JSON", ""},
                {"at", "POINT", "operating point name (default: the model's first point)", ""},
                {"input", "NAMES", "comma-separated inputs/disturbances for the B and D columns (default: all inputs)", ""}},
    .run = run_linearize,
});

}  // namespace
}  // namespace hilbench
