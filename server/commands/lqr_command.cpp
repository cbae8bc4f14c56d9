// hilbench lqr: continuous-time LQR gains for a plant linearised about a named operating point.
#include <algorithm>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "control_math/continuous_lqr.hpp"
#include "core/config_error.hpp"
#include "core/text.hpp"
#include "linearized_plant.hpp"
#include "plant/analysis/analysis_json.hpp"
#include "plant/analysis/linearization.hpp"
#include "plant/analysis/operating_point_lookup.hpp"
#include "plant/plant_definition.hpp"

namespace hilbench {
namespace {

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// "d1,d2,..." with exactly one finite value per name (state or input), each >= 0, or > 0 for R.
std::vector<double> parse_weights(const std::string& option, const std::string& text,
                                  const std::vector<std::string>& names, bool strictly_positive) {
  const std::string where = "hilbench lqr: --" + option;
  std::vector<double> values;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    const auto v = parse_finite_double(item);
    if (!v) throw cli::UsageError(where + ": '" + item + "' is not a finite number");
    values.push_back(*v);
    begin = end + 1;
  }
  const std::string list = join(names);
  if (values.size() != names.size()) {
    throw cli::UsageError(where + ": expected " + std::to_string(names.size()) + " comma-separated value" +
                          (names.size() == 1 ? "" : "s") + " (one per " + (option == "Q" ? "state" : "input") +
                          ": " + list + "), got " + std::to_string(values.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (strictly_positive ? !(values[i] > 0.0) : !(values[i] >= 0.0)) {
      throw cli::UsageError(where + ": weight for " + names[i] + " must be " + (strictly_positive ? "> 0" : ">= 0") +
                            ", got " + number_text(values[i]));
    }
  }
  return values;
}

Eigen::MatrixXd diagonal(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())).asDiagonal();
}

int run_lqr(const cli::ParsedOptions& options) {
  const LinearizedPlant linearized = linearize_from_options(options);
  const PlantDefinition& plant = linearized.plant;
  const PlantModel& model = *plant.model;
  const OperatingPoint& point = linearized.point;
  const LinearModel& lin = linearized.linear;
  const auto q = parse_weights("Q", options.get("Q"), lin.states, false);
  const auto r = parse_weights("R", options.get("R"), lin.inputs, true);

  controllers::ContinuousLqrDesign design;
  try {
    design = controllers::design_continuous_lqr(lin.A, lin.B, diagonal(q), diagonal(r));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("no LQR design for these weights at '") + point.name + "': " + e.what());
  } catch (const controllers::RiccatiError& e) {
    throw ConfigError(std::string("no stabilising LQR design for these weights at '") + point.name + "': " + e.what());
  }
  const nlohmann::json out = {{"plant", plant.name},
                              {"model", model.model_name()},
                              {"operating_point", operating_point_json(model, point)},
                              {"states", lin.states},
                              {"inputs", lin.inputs},
                              {"Q", q},
                              {"R", r},
                              {"K", matrix_json(design.K)},
                              {"closed_loop_poles", eigenvalues_json(design.closed_loop_poles)},
                              {"open_loop_poles", eigenvalues_json(sorted_eigenvalues(lin.A))},
                              {"residual", design.care.residual},
                              {"relative_residual", design.care.relative_residual}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "lqr",
    .summary = "continuous-time LQR gains about an operating point (JSON: K, closed-loop poles, residual)",
    .required = {"plant", "Q", "R"},
    .description =
        "Linearises as 'hilbench linearize' does, solves the continuous algebraic Riccati equation\n"
        "A'P + PA - PBR^-1B'P + Q = 0 with Q = diag(--Q), R = diag(--R), and prints JSON {plant, model,\n"
        "operating_point, states, inputs, Q, R, K, closed_loop_poles, open_loop_poles, residual,\n"
        "relative_residual}: u = -K x (K has one row per input, MATLAB's lqr convention), poles as {re, im},\n"
        "residual the Frobenius norm of the Riccati equation at the solution. Seed 000's design is on motor\n"
        "torque: --plant furuta-seed000 --input arm_torque_nm --Q 10,40,120,60 --R 6.",
    .options = {{"plant", "NAME", "preset name or path to a plant JSON", ""},
                {"Q", "Q1,Q2,...", "state weights (diagonal of Q), one per state, each >= 0", ""},
                {"R", "R1,...", "input weights (diagonal of R), one per input, each > 0", ""},
                {"at", "POINT", "operating point name (default: the model's first point)", ""},
                {"input", "NAMES", "comma-separated inputs/disturbances to design for (default: all inputs)", ""}},
    .run = run_lqr,
});

}  // namespace
}  // namespace hilbench
