// hilbench bench integrators: wall time and accuracy of CVODE and RK4 on a recorded input sequence.
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "input_sequence.hpp"
#include "plant/plant_definition.hpp"
#include "plant/zoh_run.hpp"
#include "util/shared_data.hpp"

namespace hilbench {
namespace {

struct Measured {
  double best_ms = 0, median_ms = 0;
  ZohTrajectory run;
  IntegratorStats stats;
};

Measured measure(const std::string& plant_name, const IntegratorSettings& settings,
                 const std::vector<std::vector<double>>& inputs, double dt, int repeats) {
  Measured m;
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    PlantDefinition plant = load_plant(plant_name);
    PlantSimulator sim(std::move(plant.model), settings);
    const auto start = std::chrono::steady_clock::now();
    m.run = run_zoh(sim, inputs, dt);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    m.stats = sim.integrator_stats();
  }
  std::sort(times.begin(), times.end());
  m.best_ms = times.front();
  m.median_ms = times[times.size() / 2];
  return m;
}

double max_state_error(const ZohTrajectory& a, const ZohTrajectory& b, std::size_t state) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k) worst = std::max(worst, std::abs(a.x[k][state] - b.x[k][state]));
  return worst;
}

int run_bench(const cli::ParsedOptions& options) {
  const std::filesystem::path record = record_or_shared_ident(options.find("record"));
  const std::string plant_name = options.get("plant");
  const PlantDefinition plant = load_plant(plant_name);
  const auto inputs = read_input_sequence(record, *plant.model);
  const double dt = options.get_double("dt");
  const int repeats = static_cast<int>(std::max(1LL, options.get_integer("repeat")));

  IntegratorSettings reference = plant.integrator;
  reference.method = IntegratorMethod::cvode;
  reference.rtol = 1e-12;
  reference.atol = 1e-14;
  reference.max_step_s = 1e-3;
  IntegratorSettings cvode = plant.integrator;
  cvode.method = IntegratorMethod::cvode;
  IntegratorSettings rk4 = plant.integrator;
  rk4.method = IntegratorMethod::rk4;

  const Measured ref = measure(plant_name, reference, inputs, dt, 1);
  const Measured cv = measure(plant_name, cvode, inputs, dt, repeats);
  const Measured rk = measure(plant_name, rk4, inputs, dt, repeats);
  const double simulated_s = static_cast<double>(inputs.size()) * dt;

  std::cout << "bench integrators: " << plant.name << ", " << inputs.size() << " input rows at " << dt * 1e3
            << " ms = " << simulated_s << " s simulated (" << record.filename().string() << "), " << repeats
            << " repeats\n";
  std::cout << "reference: CVODE rtol 1e-12 atol 1e-14 max_step 1 ms\n\n";
  std::cout << std::left << std::setw(34) << "integrator" << std::right << std::setw(10) << "best ms" << std::setw(12)
            << "median ms" << std::setw(12) << "x realtime" << std::setw(10) << "steps" << std::setw(10) << "rhs"
            << std::setw(16) << "max |dθ| rad" << std::setw(16) << "max |dω| rad/s" << "\n";
  const auto line = [&](const std::string& name, const Measured& m) {
    std::cout << std::left << std::setw(34) << name << std::right << std::fixed << std::setprecision(2) << std::setw(10)
              << m.best_ms << std::setw(12) << m.median_ms << std::setprecision(0) << std::setw(12)
              << simulated_s * 1e3 / m.best_ms << std::setw(10) << m.stats.steps << std::setw(10)
              << m.stats.rhs_evaluations << std::scientific << std::setprecision(2) << std::setw(16)
              << max_state_error(m.run, ref.run, 0) << std::setw(16) << max_state_error(m.run, ref.run, 1)
              << std::defaultfloat << "\n";
  };
  std::ostringstream cv_name, rk_name;
  cv_name << "CVODE BDF rtol " << cvode.rtol << " atol " << cvode.atol;
  rk_name << "RK4 fixed step " << rk4.rk4_step_s * 1e3 << " ms";
  line(cv_name.str(), cv);
  line(rk_name.str(), rk);
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "bench-integrators",
    .summary = "benchmark: CVODE vs RK4 wall time and error on the 50 s identification record",
    .description = "Prints wall time (best and median of --repeat runs), speed as a multiple of real time, steps,\n"
                   "right-hand-side evaluations and the largest state error against a CVODE run at rtol 1e-12.",
    .options = {{"plant", "NAME", "preset name or path to a plant JSON", "aeroshield"},
                {"record", "FILE.csv", "input record (default: the shared AeroShield identification record)", ""},
                {"dt", "S", "hold time of each input row", "0.01"},
                {"repeat", "N", "timed repetitions", "20"}},
    .run = run_bench,
});

}  // namespace
}  // namespace hilbench
