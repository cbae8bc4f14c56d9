// hilbench bench-integrators: wall time and accuracy of CVODE, ARKODE ERK and RK4 on each preset's
// reference runs, against a tight CVODE reference.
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
// Each method runs at the preset's own settings for it (the "integrator" object holds CVODE's, ARKODE's
// and RK4's); --sweep also runs a grid of settings per method, which is how the presets' were chosen.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <fstream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "input_sequence.hpp"
#include "plant/plant_definition.hpp"
#include "plant/zoh_run.hpp"
#include "util/shared_data.hpp"

namespace hilbench {
// A named namespace: the server target compiles in unity batches, where file-scope names must not collide.
namespace bench_integrators {

constexpr double kAccurateRad = 1e-5;   // the accuracy a default must reach, every angle state, every run
constexpr double kConvergedRad = 1e-7;  // the two references of a run must agree to this (100x below the target)

struct BenchRun {
  std::string name;
  std::string description;
  std::vector<double> x0;
  std::vector<std::vector<double>> inputs;
  double dt = 0.01;
  bool converged = true;  // set by references(): the reference check agreed with the reference
  [[nodiscard]] double simulated_s() const { return static_cast<double>(inputs.size()) * dt; }
};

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

// A uniform draw in [0, 1) from the raw 64-bit Mersenne Twister output, whose sequence the C++ standard
// fixes (std::uniform_real_distribution is not the same across standard libraries).
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
  double operator()() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double between(double lo, double hi) { return lo + (hi - lo) * (*this)(); }

 private:
  std::mt19937_64 engine_;
};

// The largest input each channel can take: what the model's conditioning makes of a huge command.
std::vector<double> input_limits(const PlantModel& model) {
  std::vector<double> u(model.input_specs().size(), 1e9);
  model.condition_inputs(u);
  return u;
}

// The shape of a model's seeded input, as fractions of each channel's limit (input_limits()). Chosen per
// model so that the pendulum swings large while the arm goes back and forth and sticks, and so that the run
// is not chaotic (the reference check agrees to 1e-7 rad or better: a run whose own reference is not
// converged measures the dynamics' amplification, not an integrator):
//   pulse       the amplitude range of a pulse pair
//   pause       the level between pairs is uniform within +-pause: below the arm's break-away (Furuta
//               seed000 0.455 V of 3 V, seed001 0.047 V of 10 V), or inside seed004's PWM dead zone
//               (1.88 V of 12 V), so that the arm coasts to a stop and sticks
//   dither      a uniform +-dither added on every sample
struct SeededShape {
  double pulse_lo, pulse_hi, pause, dither;
};

SeededShape seeded_shape(const std::string& preset, const PlantModel& model) {
  const std::string name = model.model_name();
  if (name == "furuta-seed000") return {0.10, 0.40, 0.08, 0.02};
  if (name == "furuta-seed001") return {0.01, 0.05, 0.003, 0.001};  // a 10 V amplifier on a light arm
  // Table 1's motor turns the arm 850x faster per volt than report-numeric's: the pulses of the latter
  // swing its pendulum through upright and over the top (chaotic on seeds 3-5).
  if (preset == "furuta-seed004-table") return {0.20, 0.45, 0.10, 0.02};
  if (name == "furuta-seed004") return {0.30, 1.00, 0.10, 0.02};
  return {0.30, 1.00, 0.15, 0.02};  // the Balboa's wheel commands, and any other model
}

// Seeded input for the rotary pendulums and the Balboa, every input channel independently: pulse pairs, a
// level +A for T then -A for T (first sign random, |A| uniform in the shape's pulse range, T uniform in
// 0.05-0.3 s), each followed by a pause at a small level for 0.3-1.5 s; on every sample the dither is
// added, so that the command changes every sample as a closed loop's does (and every sample restarts the
// integrator). Pulse pairs rather than one-signed levels: those spin a Furuta arm up to hundreds of rad/s.
std::vector<std::vector<double>> seeded_input(const std::string& preset, const PlantModel& model, std::uint64_t seed,
                                              double duration_s, double dt) {
  SeededUniform draw(seed);
  const auto limits = input_limits(model);
  const SeededShape shape = seeded_shape(preset, model);
  const auto rows = static_cast<std::size_t>(std::llround(duration_s / dt));
  std::vector<std::vector<double>> out(rows, std::vector<double>(limits.size(), 0.0));
  for (std::size_t c = 0; c < limits.size(); ++c) {
    const double limit = limits[c];
    std::size_t k = 0;
    const auto hold = [&](double level, double seconds) {
      const auto n = static_cast<std::size_t>(std::llround(seconds / dt));
      for (std::size_t i = 0; i < n && k < rows; ++i, ++k) {
        out[k][c] = std::clamp(level + draw.between(-shape.dither, shape.dither) * limit, -limit, limit);
      }
    };
    while (k < rows) {
      const double amplitude = (draw() < 0.5 ? -1.0 : 1.0) * draw.between(shape.pulse_lo, shape.pulse_hi) * limit;
      const double pulse_s = draw.between(0.05, 0.3);
      hold(amplitude, pulse_s);
      hold(-amplitude, pulse_s);
      const double pause_level = draw.between(-shape.pause, shape.pause) * limit;
      hold(pause_level, draw.between(0.3, 1.5));
    }
  }
  return out;
}

// The AeroShield's stopper run: 20 s at dt, u in volts RMS. 0-1 s off; 1.0-1.2 s 2.5 V (it swings to about
// 100° and back onto the low stopper); off; 6.0-6.1 s 3.7 V (onto the low stopper again); off; 10-15 s 3.7 V
// (over the top onto the high stopper, bouncing, then resting on it); 15-20 s off (gravity holds it
// there). On every sample a seeded dither of 0-0.05 V is added (0-3.7 V after conditioning).
std::vector<std::vector<double>> aeroshield_stopper_input(std::uint64_t seed, double dt) {
  SeededUniform draw(seed);
  const auto rows = static_cast<std::size_t>(std::llround(20.0 / dt));
  std::vector<std::vector<double>> out(rows, std::vector<double>(1, 0.0));
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) * dt + 1e-9;
    double u = 0.0;
    if (t >= 1.0 && t < 1.2) u = 2.5;
    if (t >= 6.0 && t < 6.1) u = 3.7;
    if (t >= 10.0 && t < 15.0) u = 3.7;
    out[k][0] = u + draw.between(0.0, 0.05);
  }
  return out;
}

// Where a run starts, at rest: the AeroShield hanging; a Furuta pendulum raised 1.5 rad (86°) from hanging,
// so that every run begins with a large swing (the seed004 report-numeric arm is too weak to swing it);
// the Balboa hanging below its axle (tilt pi: the model has no floor, and from upright the undamped body
// falls and swings through upright again and again, where the run's error is the unstable equilibrium's
// amplification, not an integrator's).
std::vector<double> start_state(const PlantModel& model) {
  const std::string name = model.model_name();
  std::vector<double> x(model.state_specs().size(), 0.0);
  for (const auto& op : model.operating_points()) {
    if (op.name == "hanging") x = op.state;
  }
  if (name.starts_with("furuta-")) x[index_of_signal(model.state_specs(), "alpha_rad")] -= 1.5;
  if (name == "balboa-seed002") x[index_of_signal(model.state_specs(), "tilt_rad")] = std::numbers::pi;
  return x;
}

std::vector<BenchRun> reference_runs(const PlantDefinition& plant, const cli::ParsedOptions& options) {
  const PlantModel& model = *plant.model;
  const double dt = options.get_double("dt");
  const auto first_seed = static_cast<std::uint64_t>(options.get_integer("seed"));
  const auto seeds = static_cast<std::uint64_t>(std::max(1LL, options.get_integer("seeds")));
  std::vector<BenchRun> runs;
  const auto record = options.find("record");
  if (model.model_name() == "aeroshield" || record) {
    const std::filesystem::path file = record_or_shared_ident(record);
    runs.push_back({"ident", "the identification record " + file.filename().string(), start_state(model),
                    read_input_sequence(file, model), dt});
  }
  if (record && model.model_name() != "aeroshield") return runs;
  for (std::uint64_t seed = first_seed; seed < first_seed + seeds; ++seed) {
    const std::string tag = std::to_string(seed);
    if (model.model_name() == "aeroshield") {
      runs.push_back({"stopper" + tag, "both stoppers (impacts, rest on the high one), dither seed " + tag,
                      start_state(model), aeroshield_stopper_input(seed, 0.01), 0.01});
    } else {
      runs.push_back({"seeded" + tag, "seeded stick-slip and large-swing input, seed " + tag, start_state(model),
                      seeded_input(plant.name, model, seed, 60.0, 0.01), 0.01});
    }
  }
  return runs;
}

// Runs every settings once per repetition, interleaved (so that a burst of load on the shared machine hits
// all of them alike), and keeps each one's best and median wall time.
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

// Largest difference in each angle state over every sample.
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

// The settings --sweep tries: each method's accuracy knob over a range, around the preset's other settings.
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

void write_inputs(const PlantDefinition& plant, const std::vector<BenchRun>& runs, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& run : runs) {
    const auto file = dir / (plant.name + "-" + run.name + ".csv");
    std::ofstream out(file);
    const auto specs = plant.model->input_specs();
    for (std::size_t c = 0; c < specs.size(); ++c) out << (c ? "," : "") << specs[c].name;
    out << "\n" << std::setprecision(17);
    for (const auto& row : run.inputs) {
      for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << row[c];
      out << "\n";
    }
    std::cout << "inputs of run " << run.name << ": " << file.string() << "\n";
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
