#pragma once
// The reference runs of `hilbench bench-integrators`: the inputs each preset is integrated through, and
// where each run starts.
//
// Reference runs (start_state() says where each starts):
//   AeroShield  "ident":   the real device's 50 s identification record (../shared/data/aeroshield_ident.csv,
//                          or --record), 5001 rows held --dt each; its input changes 13 times.
//               "stopper": 20 s at 10 ms, a fixed shape with a seeded dither on every sample (a closed loop's
//                          command changes every sample): swings onto the low stopper at -50°, then full
//                          thrust over the top onto the high stopper, bouncing and coming to rest there.
//   the others  "seeded":  60 s at 10 ms of a seeded input that makes the arm stick and slip and the
//                          pendulum swing large (seeded_input() for the recipe).
// The seeded runs are repeated for --seeds seeds (--seed, --seed + 1, ...; default 1..20): a setting that is
// accurate on one input only just is often not on the next (RK4 at 2 ms on the AeroShield: 9.6e-6 rad on
// seed 1, 1.9e-5 on seed 4). Every reference is checked against a second tight method of another family;
// a run whose two references differ by more than kConvergedRad, or in their events, is chaotic (it measures
// the dynamics' amplification, not an integrator) and is left out of the verdict, with a warning.
#include <filesystem>
#include <string>
#include <vector>

#include "cli/options.hpp"
#include "plant/plant_definition.hpp"

namespace hilbench::bench_integrators {

struct BenchRun {
  std::string name;
  std::string description;
  std::vector<double> x0;
  std::vector<std::vector<double>> inputs;
  double dt = 0.01;
  bool converged = true;  // set by references(): the reference check agreed with the reference
  [[nodiscard]] double simulated_s() const { return static_cast<double>(inputs.size()) * dt; }
};


// The preset's runs for --dt, --seed, --seeds and --record.
[[nodiscard]] std::vector<BenchRun> reference_runs(const PlantDefinition& plant, const cli::ParsedOptions& options);

// Writes each run's input as DIR/PRESET-RUN.csv, in the columns `hilbench sim` reads.
void write_inputs(const PlantDefinition& plant, const std::vector<BenchRun>& runs, const std::filesystem::path& dir);

}  // namespace hilbench::bench_integrators
