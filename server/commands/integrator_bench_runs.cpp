#include "integrator_bench_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>

#include "core/random_source.hpp"
#include "input_sequence.hpp"
#include "util/shared_data.hpp"

namespace hilbench::bench_integrators {

namespace {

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
  RandomSource draw(seed);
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
        out[k][c] = std::clamp(level + draw.uniform(-shape.dither, shape.dither) * limit, -limit, limit);
      }
    };
    while (k < rows) {
      const double amplitude = (draw.uniform01() < 0.5 ? -1.0 : 1.0) * draw.uniform(shape.pulse_lo, shape.pulse_hi) * limit;
      const double pulse_s = draw.uniform(0.05, 0.3);
      hold(amplitude, pulse_s);
      hold(-amplitude, pulse_s);
      const double pause_level = draw.uniform(-shape.pause, shape.pause) * limit;
      hold(pause_level, draw.uniform(0.3, 1.5));
    }
  }
  return out;
}

// The AeroShield's stopper run: 20 s at dt, u in volts RMS. 0-1 s off; 1.0-1.2 s 2.5 V (it swings to about
// 100° and back onto the low stopper); off; 6.0-6.1 s 3.7 V (onto the low stopper again); off; 10-15 s 3.7 V
// (over the top onto the high stopper, bouncing, then resting on it); 15-20 s off (gravity holds it
// there). On every sample a seeded dither of 0-0.05 V is added (0-3.7 V after conditioning).
std::vector<std::vector<double>> aeroshield_stopper_input(std::uint64_t seed, double dt) {
  RandomSource draw(seed);
  const auto rows = static_cast<std::size_t>(std::llround(20.0 / dt));
  std::vector<std::vector<double>> out(rows, std::vector<double>(1, 0.0));
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) * dt + 1e-9;
    double u = 0.0;
    if (t >= 1.0 && t < 1.2) u = 2.5;
    if (t >= 6.0 && t < 6.1) u = 3.7;
    if (t >= 10.0 && t < 15.0) u = 3.7;
    out[k][0] = u + draw.uniform(0.0, 0.05);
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


}  // namespace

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

}  // namespace hilbench::bench_integrators
