#pragma once
// The measuring half of `hilbench bench-integrators`: a run integrated at given settings, timed over
// interleaved repetitions, its errors against a reference, and the settings of the reference, its check
// and the --sweep grid.
#include <cstdint>
#include <string>
#include <vector>

#include "integrator_bench_runs.hpp"
#include "plant/integrator_settings.hpp"
#include "plant/zoh_run.hpp"

namespace hilbench::bench_integrators {

constexpr double kAccurateRad = 1e-5;   // the accuracy a default must reach, every angle state, every run
constexpr double kConvergedRad = 1e-7;  // the two references of a run must agree to this (100x below the target)


struct Measured {
  std::vector<double> wall_ms;  // every repetition
  double best_ms = 0, median_ms = 0;
  ZohTrajectory run;
  IntegratorStats stats;
  std::vector<std::uint64_t> events;  // per guard
  std::string failure;                // the integrator's error, if the run did not complete
  [[nodiscard]] std::uint64_t total_events() const {
    std::uint64_t n = 0;
    for (const auto e : events) n += e;
    return n;
  }
};

// Runs every settings once per repetition, interleaved (so that a burst of load on the shared machine hits
// all of them alike), and keeps each one's best and median wall time and the last repetition's trajectory.
[[nodiscard]] std::vector<Measured> measure(const std::string& plant_name, const std::vector<IntegratorSettings>& settings,
                                            const BenchRun& run, int repeats);

// The indices of the model's angle states (unit rad): the states the accuracy is judged on.
[[nodiscard]] std::vector<std::size_t> angle_states(const PlantModel& model);

// Largest difference in each of `states` over every sample (infinite when the runs differ in length).
[[nodiscard]] std::vector<double> max_errors(const ZohTrajectory& a, const ZohTrajectory& b,
                                             const std::vector<std::size_t>& states);

[[nodiscard]] IntegratorSettings with_method(IntegratorSettings s, IntegratorMethod m);
// The reference: CVODE at rtol 1e-12.
[[nodiscard]] IntegratorSettings reference_settings(const IntegratorSettings& preset);
// Its check by another method family: ARKODE Dormand-Prince 5(4) at the same tolerances.
[[nodiscard]] IntegratorSettings reference_check_settings(const IntegratorSettings& preset);
// The settings --sweep tries: each method's accuracy knob over a range, around the preset's other settings.
[[nodiscard]] std::vector<IntegratorSettings> sweep_settings(const IntegratorSettings& preset);

}  // namespace hilbench::bench_integrators
