#include "integrator_bench_measure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "plant/plant_simulator.hpp"

namespace hilbench::bench_integrators {

std::vector<Measured> measure(const std::string& plant_name, const std::vector<IntegratorSettings>& settings,
                              const BenchRun& run, int repeats) {
  std::vector<Measured> out(settings.size());
  for (int rep = 0; rep < repeats; ++rep) {
    for (std::size_t i = 0; i < settings.size(); ++i) {
      if (!out[i].failure.empty()) continue;
      PlantDefinition plant = load_plant(plant_name);
      PlantSimulator sim(std::move(plant.model), settings[i]);
      sim.reset(0.0, run.x0);
      const auto start = std::chrono::steady_clock::now();
      ZohTrajectory trajectory;
      try {
        trajectory = run_zoh(sim, run.inputs, run.dt);
      } catch (const std::exception& e) {  // a setting the method cannot handle (an explicit method on a stiff plant)
        out[i].failure = e.what();
        continue;
      }
      out[i].wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      if (rep + 1 == repeats) {
        out[i].run = std::move(trajectory);
        out[i].stats = sim.integrator_stats();
        out[i].events = sim.event_counts();
      }
    }
  }
  for (auto& m : out) {
    if (!m.failure.empty()) {
      m.best_ms = m.median_ms = std::numeric_limits<double>::infinity();
      continue;
    }
    std::vector<double> sorted = m.wall_ms;
    std::sort(sorted.begin(), sorted.end());
    m.best_ms = sorted.front();
    m.median_ms = sorted[sorted.size() / 2];
  }
  return out;
}

std::vector<std::size_t> angle_states(const PlantModel& model) {
  std::vector<std::size_t> out;
  const auto specs = model.state_specs();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].unit == "rad") out.push_back(i);
  }
  return out;
}

std::vector<double> max_errors(const ZohTrajectory& a, const ZohTrajectory& b, const std::vector<std::size_t>& states) {
  if (a.x.size() != b.x.size()) return std::vector<double>(states.size(), std::numeric_limits<double>::infinity());
  std::vector<double> worst(states.size(), 0.0);
  for (std::size_t k = 0; k < a.x.size() && k < b.x.size(); ++k) {
    for (std::size_t j = 0; j < states.size(); ++j) {
      const double d = std::abs(a.x[k][states[j]] - b.x[k][states[j]]);
      worst[j] = std::isfinite(d) ? std::max(worst[j], d) : std::numeric_limits<double>::infinity();
    }
  }
  return worst;
}

IntegratorSettings with_method(IntegratorSettings s, IntegratorMethod m) {
  s.method = m;
  return s;
}

IntegratorSettings reference_settings(const IntegratorSettings& preset) {
  IntegratorSettings s = with_method(preset, IntegratorMethod::cvode);
  s.rtol = 1e-12;
  s.atol = 1e-14;
  s.max_step_s = 1e-3;
  return s;
}

// An independent check of the reference: another method family (explicit Runge-Kutta, Dormand-Prince 5(4))
// at the same tolerances. (Not Fehlberg 8(7): at rtol 1e-12 it fails its error test repeatedly on some
// AeroShield stopper runs, seeds 6 and 9. Not Verner 6(5): SUNDIALS 6.4's ARKODE_VERNER_8_5_6 is far less
// accurate than its tolerance on these plants, 2.5e-6 rad at rtol 1e-8 on the AeroShield record where
// Dormand-Prince reaches 1e-8.)
IntegratorSettings reference_check_settings(const IntegratorSettings& preset) {
  IntegratorSettings s = with_method(preset, IntegratorMethod::arkode);
  s.arkode_table = "ARKODE_DORMAND_PRINCE_7_4_5";
  s.arkode_rtol = 1e-12;
  s.arkode_atol = 1e-14;
  s.arkode_max_step_s = 1e-3;
  return s;
}

std::vector<IntegratorSettings> sweep_settings(const IntegratorSettings& preset) {
  std::vector<IntegratorSettings> out;
  for (const double rtol : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    IntegratorSettings s = with_method(preset, IntegratorMethod::cvode);
    s.rtol = rtol;
    s.atol = rtol * 1e-2;
    out.push_back(s);
  }
  for (const char* table : {"ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_DORMAND_PRINCE_7_4_5", "ARKODE_CASH_KARP_6_4_5"}) {
    for (const double rtol : {1e-6, 1e-7, 1e-8, 1e-9}) {
      for (const double max_step : {0.00125, 0.0025, 0.005, 0.01, 0.02}) {
        IntegratorSettings s = with_method(preset, IntegratorMethod::arkode);
        s.arkode_table = table;
        s.arkode_rtol = rtol;
        s.arkode_atol = rtol * 1e-2;
        s.arkode_max_step_s = max_step;
        out.push_back(s);
      }
    }
  }
  // Steps that divide the reference runs' 10 ms rows (and so 20 ms), so that every row ends on a step:
  // 10, 5, 2.5, 2, 10/6, 10/7, 1.25, 1, 0.5, 0.25, 0.1 ms.
  for (const double h : {0.01, 0.005, 0.0025, 0.002, 0.01 / 6, 0.01 / 7, 0.00125, 0.001, 0.0005, 0.00025, 0.0001}) {
    IntegratorSettings s = with_method(preset, IntegratorMethod::rk4);
    s.rk4_step_s = h;
    out.push_back(s);
  }
  return out;
}

}  // namespace hilbench::bench_integrators
