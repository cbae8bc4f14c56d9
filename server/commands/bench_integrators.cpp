// hilbench bench-integrators: wall time and accuracy of CVODE, ARKODE ERK and RK4 on each preset's
// reference runs (integrator_bench_runs.hpp), against a tight CVODE reference checked by ARKODE
// (integrator_bench_measure.hpp); prints a table per run, the totals per preset, and with --all a summary.
// Each method runs at the preset's own settings for it (the "integrator" object holds CVODE's, ARKODE's
// and RK4's); --sweep also runs a grid of settings per method, which is how the presets' were chosen.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "cli/command.hpp"
#include "integrator_bench_measure.hpp"
#include "integrator_bench_runs.hpp"
#include "plant/plant_definition.hpp"

namespace hilbench {
// A named namespace: the server target compiles in unity batches, where file-scope names must not collide.
namespace bench_integrators {

std::string sci(double v, int precision = 2) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(precision) << v;
  return out.str();
}

std::string fixed(double v, int precision) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}

std::string times_real_time(double simulated_s, double wall_ms) {
  return std::isfinite(wall_ms) ? fixed(simulated_s * 1e3 / wall_ms, 0) + "x" : "-";
}

std::string event_summary(const PlantModel& model, const std::vector<std::uint64_t>& events) {
  if (events.empty()) return "none (no guards)";
  std::string out;
  const auto guards = model.guard_specs();
  for (std::size_t i = 0; i < events.size(); ++i) out += (i ? ", " : "") + guards[i].name + " " + std::to_string(events[i]);
  return out;
}

struct Row {
  IntegratorSettings settings;
  double best_ms = 0;          // summed over the runs
  std::vector<double> errors;  // per angle state, worst over the runs
  bool events_match = true;    // the reference's guard events on every run
  std::string failure;
};

// Accurate: within kAccurateRad of the reference in every angle state at every sample of every run. The
// guard events are compared and shown ('*') but do not decide: a stick-slip event the reference finds can
// be a grazing one (a joint's speed just touching zero), which a step grid catches or misses by where its
// steps fall, not by their size (furuta-seed000, seed 20: RK4 at 2 ms catches it, at 1.25 ms misses it,
// at 1 ms catches it), and whose consequences the angle error measures.
bool accurate(const Row& r) {
  return r.failure.empty() &&
         std::all_of(r.errors.begin(), r.errors.end(), [](double e) { return e <= kAccurateRad; });
}

constexpr int kNameWidth = 66;

void print_header(const PlantModel& model, const std::vector<std::size_t>& angles) {
  std::cout << std::left << std::setw(kNameWidth) << "integrator" << std::right << std::setw(10) << "best ms"
            << std::setw(11) << "median ms" << std::setw(12) << "x realtime" << std::setw(9) << "steps" << std::setw(10)
            << "rhs" << std::setw(8) << "events";
  for (const auto i : angles) std::cout << "  " << std::setw(14) << ("max |d" + model.state_specs()[i].name + "|");
  std::cout << "\n";
}

void print_row(const std::string& name, const Measured& m, double simulated_s, const std::vector<double>& errors,
               bool events_match) {
  std::cout << std::left << std::setw(kNameWidth) << name << std::right;
  if (!m.failure.empty()) {
    std::cout << "  failed: " << m.failure << "\n";
    return;
  }
  std::cout << std::setw(10) << fixed(m.best_ms, 2) << std::setw(11) << fixed(m.median_ms, 2) << std::setw(12)
            << times_real_time(simulated_s, m.best_ms) << std::setw(9) << m.stats.steps << std::setw(10)
            << m.stats.rhs_evaluations << std::setw(7) << m.total_events() << (events_match ? " " : "*");
  for (const double e : errors) std::cout << "  " << std::setw(14) << sci(e);
  std::cout << "\n";
}

// A run's reference, and whether it is converged: the reference check (another method family at the same
// tight tolerances) agrees with it to kConvergedRad in every angle state and has the same guard events.
struct Reference {
  Measured run;
  std::vector<double> check_errors;
  bool check_events_match = false;
  std::string check_failure;
  [[nodiscard]] bool converged() const {
    return check_failure.empty() && check_events_match &&
           std::all_of(check_errors.begin(), check_errors.end(), [](double e) { return e <= kConvergedRad; });
  }
};

std::vector<Reference> references(const std::string& plant_name, const PlantDefinition& plant,
                                  std::vector<BenchRun>& runs) {
  const PlantModel& model = *plant.model;
  const auto angles = angle_states(model);
  std::vector<Reference> out;
  for (BenchRun& run : runs) {
    Reference r;
    r.run = measure(plant_name, {reference_settings(plant.integrator)}, run, 1).front();
    if (!r.run.failure.empty()) throw std::runtime_error("the reference run " + run.name + " failed: " + r.run.failure);
    const Measured check = measure(plant_name, {reference_check_settings(plant.integrator)}, run, 1).front();
    r.check_failure = check.failure;
    if (check.failure.empty()) {
      r.check_errors = max_errors(check.run, r.run.run, angles);
      r.check_events_match = check.events == r.run.events;
    }
    run.converged = r.converged();
    std::cout << "\nrun " << run.name << ": " << run.description << "; " << run.inputs.size() << " input rows at "
              << fixed(run.dt * 1e3, 1) << " ms = " << fixed(run.simulated_s(), 2) << " s simulated\n";
    std::cout << "  reference: " << describe(reference_settings(plant.integrator)) << "; guard events "
              << event_summary(model, r.run.events) << "\n";
    std::cout << "  reference check, " << describe(reference_check_settings(plant.integrator)) << ":";
    if (!r.check_failure.empty()) {
      std::cout << " failed: " << r.check_failure;
    } else {
      for (std::size_t j = 0; j < angles.size(); ++j) {
        std::cout << " max |d" << model.state_specs()[angles[j]].name << "| " << sci(r.check_errors[j]);
      }
      std::cout << (r.check_events_match ? ", same events" : ", DIFFERENT EVENTS");
    }
    if (!run.converged) {
      std::cout << "\n  NOT CONVERGED ("
                << (r.check_failure.empty() ? "the references differ by more than " + sci(kConvergedRad, 0) +
                                                  " rad or in their events: a chaotic run"
                                            : std::string("the reference check failed"))
                << "), left out of the verdict";
    }
    std::cout << "\n  angle ranges in the reference:";
    for (const auto i : angles) {
      double lo = 1e300, hi = -1e300;
      for (const auto& x : r.run.run.x) lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
      std::cout << " " << model.state_specs()[i].name << " " << fixed(lo, 3) << " .. " << fixed(hi, 3);
    }
    std::cout << "\n";
    out.push_back(std::move(r));
  }
  return out;
}

// Runs `candidates` on every converged run of the preset, prints one table per run, and returns one row per
// candidate with its summed best wall time and worst errors over those runs.
std::vector<Row> bench_candidates(const std::string& plant_name, const PlantDefinition& plant,
                                  const std::vector<BenchRun>& runs, const std::vector<Reference>& refs,
                                  const std::vector<IntegratorSettings>& candidates, int repeats) {
  const PlantModel& model = *plant.model;
  const auto angles = angle_states(model);
  std::vector<Row> rows;
  for (const auto& c : candidates) rows.push_back({c, 0.0, std::vector<double>(angles.size(), 0.0), true, {}});
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const BenchRun& run = runs[r];
    if (!run.converged) continue;
    std::cout << "\nrun " << run.name << " (" << fixed(run.simulated_s(), 2) << " s simulated):\n";
    print_header(model, angles);
    const std::vector<Measured> measured = measure(plant_name, candidates, run, repeats);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto errors = max_errors(measured[i].run, refs[r].run.run, angles);
      const bool events_match = measured[i].failure.empty() && measured[i].events == refs[r].run.events;
      print_row(describe(candidates[i]), measured[i], run.simulated_s(), errors, events_match);
      rows[i].best_ms += measured[i].best_ms;
      rows[i].events_match = rows[i].events_match && events_match;
      if (rows[i].failure.empty()) rows[i].failure = measured[i].failure;
      for (std::size_t j = 0; j < errors.size(); ++j) rows[i].errors[j] = std::max(rows[i].errors[j], errors[j]);
    }
  }
  return rows;
}

const Row* fastest_accurate(const std::vector<Row>& rows) {
  const Row* best = nullptr;
  for (const Row& r : rows) {
    if (accurate(r) && (!best || r.best_ms < best->best_ms)) best = &r;
  }
  return best;
}

struct PresetResult {
  std::string name;
  IntegratorSettings preset;
  double simulated_s = 0;  // over the converged runs
  std::size_t runs = 0, excluded = 0;
  std::vector<Row> rows;   // cvode, arkode, rk4 at the preset's settings
};

void print_totals(const std::vector<Row>& rows, double simulated_s) {
  for (const Row& r : rows) {
    std::cout << "  " << std::left << std::setw(kNameWidth) << describe(r.settings) << std::right << std::setw(9)
              << times_real_time(simulated_s, r.best_ms) << "  worst";
    for (const double e : r.errors) std::cout << " " << sci(e);
    std::cout << " rad  " << (accurate(r) ? "accurate" : "NOT accurate") << (r.events_match ? "" : ", events differ")
              << "\n";
  }
}


PresetResult bench_preset(const std::string& plant_name, const cli::ParsedOptions& options, int repeats) {
  const PlantDefinition plant = load_plant(plant_name);
  auto runs = reference_runs(plant, options);
  PresetResult result{plant.name, plant.integrator, 0.0, runs.size(), 0, {}};
  std::cout << "\n=== " << plant.name << " (model " << plant.model->model_name() << "), default "
            << describe(plant.integrator) << "\n";
  if (const auto dir = options.find("write-inputs")) write_inputs(plant, runs, *dir);
  const std::vector<Reference> refs = references(plant_name, plant, runs);
  for (const auto& r : runs) {
    if (r.converged) result.simulated_s += r.simulated_s();
    else ++result.excluded;
  }
  if (result.excluded == runs.size()) throw std::runtime_error(plant.name + ": no run has a converged reference");
  const std::vector<IntegratorSettings> methods{with_method(plant.integrator, IntegratorMethod::cvode),
                                                with_method(plant.integrator, IntegratorMethod::arkode),
                                                with_method(plant.integrator, IntegratorMethod::rk4)};
  result.rows = bench_candidates(plant_name, plant, runs, refs, methods, repeats);
  std::cout << "\n" << plant.name << " over " << runs.size() - result.excluded << " runs ("
            << fixed(result.simulated_s, 2) << " s simulated"
            << (result.excluded ? ", " + std::to_string(result.excluded) + " not converged left out" : "") << "):\n";
  print_totals(result.rows, result.simulated_s);
  if (const Row* fastest = fastest_accurate(result.rows)) {
    std::cout << "  fastest accurate: " << integrator_method_name(fastest->settings.method)
              << (fastest->settings.method == plant.integrator.method
                      ? ", the preset's default"
                      : "; the preset's default is " + std::string(integrator_method_name(plant.integrator.method)))
              << "\n";
  } else {
    std::cout << "  no method is accurate to " << sci(kAccurateRad, 0) << " rad at the preset's settings\n";
  }
  if (options.has("sweep")) {
    std::cout << "\nsweep of " << plant.name << ":";
    const auto rows = bench_candidates(plant_name, plant, runs, refs, sweep_settings(plant.integrator), repeats);
    std::cout << "\nsweep of " << plant.name << ", the fastest accurate settings of each method:\n";
    std::vector<Row> best_rows;
    for (const IntegratorMethod m : {IntegratorMethod::cvode, IntegratorMethod::arkode, IntegratorMethod::rk4}) {
      std::vector<Row> of_method;
      for (const Row& r : rows) {
        if (r.settings.method == m) of_method.push_back(r);
      }
      if (const Row* best = fastest_accurate(of_method)) {
        best_rows.push_back(*best);
      } else {
        std::cout << "  " << integrator_method_name(m) << ": no setting accurate\n";
      }
    }
    print_totals(best_rows, result.simulated_s);
  }
  return result;
}

int run_bench(const cli::ParsedOptions& options) {
  const int repeats = static_cast<int>(std::max(1LL, options.get_integer("repeat")));
  std::vector<std::string> presets;
  if (options.has("all")) {
    if (options.has("record")) throw cli::UsageError("bench-integrators: --all runs each preset's own runs; drop --record");
    for (const auto& p : list_presets()) presets.push_back(p.name);
  } else {
    presets.push_back(options.get("plant"));
  }
  std::cout << "bench integrators: " << repeats << " repetitions of each run, the methods interleaved; wall time best"
            << " and median of them; errors against the reference at every sample; accurate = max error <= "
            << sci(kAccurateRad, 0) << " rad in every angle state on every run ('*': the guard events differ from"
            << " the reference's)\n";
  std::vector<PresetResult> results;
  for (const auto& name : presets) results.push_back(bench_preset(name, options, repeats));
  if (results.size() > 1) {
    std::cout << "\n=== summary: x real time over each preset's converged runs (worst angle error, rad); [x] the"
              << " fastest accurate, (d) the preset's default\n";
    std::cout << std::left << std::setw(26) << "preset" << std::setw(8) << "runs" << std::setw(28) << "cvode"
              << std::setw(28) << "arkode" << std::setw(28) << "rk4" << "\n";
    for (const auto& r : results) {
      const Row* fastest = fastest_accurate(r.rows);
      std::cout << std::left << std::setw(26) << r.name
                << std::setw(8) << (std::to_string(r.runs - r.excluded) + "/" + std::to_string(r.runs));
      for (const Row& row : r.rows) {
        const std::string cell = times_real_time(r.simulated_s, row.best_ms) + " (" +
                                 sci(*std::max_element(row.errors.begin(), row.errors.end()), 1) + ")" +
                                 (row.events_match ? "" : "*") + (&row == fastest ? " [x]" : "") +
                                 (row.settings.method == r.preset.method ? " (d)" : "");
        std::cout << std::setw(28) << cell;
      }
      std::cout << "\n";
    }
  }
  return 0;
}

}  // namespace bench_integrators

namespace {

using bench_integrators::run_bench;

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "bench-integrators",
    .summary = "benchmark: CVODE, ARKODE ERK and RK4 wall time and error on each preset's reference runs",
    .alternatives = {{"plant", "all"}},
    .description =
        "For each reference run of the preset, prints wall time (best and median of --repeat runs, the methods\n"
        "interleaved), speed as a multiple of real time, steps, right-hand-side evaluations, guard events and\n"
        "the largest error in each angle state against a CVODE run at rtol 1e-12 (itself checked against\n"
        "ARKODE Dormand-Prince 5(4) at rtol 1e-12; a run whose two references differ by more than 1e-7 rad is\n"
        "chaotic and left out). Each method runs at the preset's own settings for it; accurate means within\n"
        "1e-5 rad in every angle state on every run ('*': guard events that differ from the reference's).\n"
        "Runs: the AeroShield replays its identification record (default: ../shared/data/aeroshield_ident.csv)\n"
        "and a run onto both stoppers per seed; the other presets a 60 s seeded input per seed that makes the\n"
        "arm stick and slip and the pendulum swing large. Seeds --seed .. --seed + --seeds - 1.\n"
        "--sweep also runs a grid of settings for each method.",
    .options = {{"plant", "NAME", "preset name or path to a plant JSON", "aeroshield"},
                {"all", "", "every preset in fixtures/plants, then a summary table", ""},
                {"record", "FILE.csv", "input record (default: the shared AeroShield identification record)", ""},
                {"dt", "S", "hold time of each row of the record", "0.01"},
                {"repeat", "N", "timed repetitions", "20"},
                {"seed", "N", "first seed of the generated inputs", "1"},
                {"seeds", "N", "number of seeds (one seeded run each)", "20"},
                {"sweep", "", "also run a grid of settings for each method", ""},
                {"write-inputs", "DIR", "write each run's input as DIR/PRESET-RUN.csv (for hilbench sim)", ""}},
    .run = run_bench,
});

}  // namespace
}  // namespace hilbench

