// hilbench fit: replay a recorded identification experiment through a plant and report the NRMSE fit.
// Until the live demo exists this is the README's main job: it shows the model reproduces a real device.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "input_sequence.hpp"
#include "plant/plant_definition.hpp"
#include "plant/zoh_run.hpp"
#include "util/csv_table.hpp"
#include "util/fit_metrics.hpp"
#include "util/shared_data.hpp"

namespace hilbench {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

int run_fit(const cli::ParsedOptions& options) {
  const std::filesystem::path record = record_or_shared_ident(options.find("record"));
  PlantDefinition plant = load_plant(options.get("plant"));
  if (options.has("integrator")) plant.integrator.method = parse_integrator_method(options.get("integrator"), "--integrator");
  const double dt = options.get_double("dt");
  if (!(dt > 0.0)) throw cli::UsageError("hilbench fit: --dt must be > 0");
  const std::string measured_name = options.get("measured");
  const std::string simulated_name = options.get("simulated");
  const std::size_t simulated_index = index_of_signal(plant.model->state_specs(), simulated_name);
  if (simulated_index == static_cast<std::size_t>(-1)) {
    throw ConfigError("--simulated: the plant has no state '" + simulated_name + "'");
  }
  const CsvTable table = read_csv(record);
  const std::vector<double> measured = table.numeric_column(measured_name);
  if (measured.empty()) throw ConfigError(record.string() + ": no data rows after the header (a fit needs samples)");
  const auto inputs = read_input_sequence(record, *plant.model);

  PlantSimulator sim(std::move(plant.model), plant.integrator);
  const auto start = std::chrono::steady_clock::now();
  const ZohTrajectory run = run_zoh(sim, inputs, dt);
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::vector<double> simulated;
  for (const auto& x : run.x) simulated.push_back(x[simulated_index]);

  double sum_sq = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) sum_sq += std::pow(measured[i] - simulated[i], 2);
  const double rms = std::sqrt(sum_sq / static_cast<double>(measured.size()));
  const double fit = nrmse_fit_percent(measured, simulated);

  std::cout << std::fixed << std::setprecision(2);
  std::cout << "plant     " << plant.name << " (" << plant.file.string() << ")\n"
            << "record    " << record.string() << ": " << measured.size() << " samples at " << dt * 1000 << " ms ("
            << measured.size() * dt << " s)\n"
            << "integrator " << (plant.integrator.method == IntegratorMethod::cvode ? "CVODE BDF" : "RK4") << ", "
            << std::setprecision(1) << wall_ms << " ms wall for " << measured.size() * dt << " s simulated\n"
            << std::setprecision(2) << "fit       " << fit << " % NRMSE (" << measured_name << " vs " << simulated_name
            << ")\n"
            << "error     RMS " << rms * kRadToDeg << " deg, max " << max_abs_difference(measured, simulated) * kRadToDeg
            << " deg\n";
  if (options.has("out")) {
    std::ofstream file(options.get("out"), std::ios::binary);
    if (!file) throw ConfigError(options.get("out") + ": cannot open for writing");
    CsvWriter csv(file);
    csv.header({"t", measured_name, simulated_name});
    for (std::size_t i = 0; i < measured.size(); ++i) csv.row({run.t[i], measured[i], simulated[i]});
    std::cout << "wrote     " << options.get("out") << "\n";
  }
  const double threshold = options.get_double("min-fit");
  if (fit < threshold) {
    std::cout << "FAIL      fit below --min-fit " << threshold << " %\n";
    return 1;
  }
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "fit",
    .summary = "replay a recorded experiment through a plant and print the NRMSE fit",
    .description = "Default record: ../shared/data/aeroshield_ident.csv (a real AeroShield, 5000 samples at 10 ms).\n"
                   "fit = 100 (1 - |y - y_sim| / |y - mean(y)|). Exit 1 if the fit is below --min-fit.",
    .options = {{"plant", "NAME", "preset name or path to a plant JSON", "aeroshield"},
                {"record", "FILE.csv", "record with the plant's input columns and the measured column", ""},
                {"dt", "S", "sample period of the record", "0.01"},
                {"measured", "COLUMN", "measured output column of the record", "y_rad"},
                {"simulated", "STATE", "plant state compared with it", "theta_rad"},
                {"integrator", "METHOD", "cvode or rk4 (default: the plant file's)", ""},
                {"out", "FILE.csv", "also write t, measured, simulated", ""},
                {"min-fit", "PCT", "exit 1 below this fit", "0"}},
    .run = run_fit,
});

}  // namespace
}  // namespace hilbench
