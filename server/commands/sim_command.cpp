// hilbench sim: run a plant offline against an input CSV held for --dt per row.
#include <fstream>
#include <iostream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "input_sequence.hpp"
#include "plant/plant_definition.hpp"
#include "plant/zoh_run.hpp"
#include "util/csv_table.hpp"

namespace hilbench {
namespace {

int run_sim(const cli::ParsedOptions& options) {
  PlantDefinition plant = load_plant(options.get("plant"));
  if (options.has("integrator")) plant.integrator.method = parse_integrator_method(options.get("integrator"), "--integrator");
  const double dt = options.get_double("dt");
  if (!(dt > 0.0)) throw cli::UsageError("hilbench sim: --dt must be > 0, got " + options.get("dt"));
  const auto inputs = read_input_sequence(options.get("input"), *plant.model);

  PlantSimulator sim(std::move(plant.model), plant.integrator);
  const ZohTrajectory run = run_zoh(sim, inputs, dt);

  std::ofstream file;
  if (options.has("out")) {
    file.open(options.get("out"), std::ios::binary);
    if (!file) throw ConfigError(options.get("out") + ": cannot open for writing");
  }
  std::ostream& out = options.has("out") ? file : std::cout;
  CsvWriter csv(out);
  std::vector<std::string> header{"t"};
  for (const auto& s : sim.model().state_specs()) header.push_back(s.name);
  for (const auto& s : sim.model().input_specs()) header.push_back(s.name);
  csv.header(header);
  std::vector<double> row;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    row.assign(1, run.t[k]);
    row.insert(row.end(), run.x[k].begin(), run.x[k].end());
    row.insert(row.end(), inputs[k].begin(), inputs[k].end());
    csv.row(row);
  }
  out.flush();
  if (!out) throw std::runtime_error("writing the output failed");
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "sim",
    .summary = "simulate a plant offline against an input CSV",
    .required = {"plant", "input"},
    .description =
        "Reads the plant's input columns (u_vrms for the AeroShield; other columns are ignored), holds each row\n"
        "for --dt seconds starting at rest, and writes CSV 't,<states...>,<inputs...>': row k is the state at\n"
        "t = k*dt, the instant input row k starts to act.",
    .options = {{"plant", "NAME", "preset name or path to a plant JSON", "aeroshield"},
                {"input", "FILE.csv", "input sequence with one column per plant input", ""},
                {"dt", "S", "hold time of each input row in seconds", "0.01"},
                {"out", "FILE.csv", "write the trajectory here instead of stdout", ""},
                {"integrator", "METHOD", "override the plant file's integrator: cvode or rk4", ""}},
    .run = run_sim,
});

}  // namespace
}  // namespace hilbench
