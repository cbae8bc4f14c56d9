// identify's exact Jacobian: forward sensitivities carried through the same RK4 run as the residuals
// (plant/sensitivity_plant.hpp) against central differences of the residuals themselves, on runs that
// go through every kind of event the models have (AeroShield impacts, captures on a stopper and
// releases; Furuta stick, slip and break-away), and the fit they give.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/random_source.hpp"
#include "identify/output_error_fit.hpp"
#include "plant/plant_definition.hpp"
#include "plant/plant_simulator.hpp"
#include "plant/sensitivity_plant.hpp"
#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

struct Schedule {
  double dt = 0.01;
  std::vector<double> levels;  // one input per sample
};

// A truth run of `plant` with some parameters scaled: the measured angle(s) of an experiment.
using Values = std::vector<std::pair<std::string, double>>;

// The preset with some parameters set: the structure both the truth and the fit share.
PlantDefinition plant_with(const std::string& preset, const Values& values) {
  PlantDefinition def = load_plant(preset);
  for (const auto& [name, value] : values) def.model->parameters().set(name, value);
  def.model->parameters_changed();
  return def;
}

IdentExperiment experiment(const std::string& preset, const Values& values, const Values& factors, const Schedule& u, const std::vector<double>& x0,
                           const std::vector<std::size_t>& measured, std::map<std::string, std::uint64_t>* events = nullptr) {
  PlantDefinition def = plant_with(preset, values);
  for (const auto& [name, factor] : factors) def.model->parameters().set(name, def.model->parameters().get(name) * factor);
  def.model->parameters_changed();
  PlantSimulator sim(std::move(def.model), def.integrator);
  IdentExperiment e;
  e.source = preset + " truth";
  e.kind = "simulated";
  for (std::size_t c : measured) {
    MeasuredChannel ch;
    ch.column = ch.signal = sim.model().state_specs()[c].name;
    ch.index = c;
    ch.start = x0[c];
    e.channels.push_back(ch);
  }
  sim.reset(0.0, x0);
  for (std::size_t k = 0; k < u.levels.size(); ++k) {
    const double t = static_cast<double>(k) * u.dt;
    sim.advance_to(t);
    e.input_start_s.push_back(t);
    e.sample_s.push_back(t);
    e.inputs.push_back({u.levels[k]});
    for (std::size_t c = 0; c < measured.size(); ++c) e.channels[c].values.push_back(sim.state()[measured[c]]);
    sim.set_inputs(std::vector<double>{u.levels[k]});
  }
  e.score_end = e.samples();
  if (events != nullptr) {
    for (const auto& g : sim.model().guard_specs()) (*events)[g.name] = sim.event_count(g.name);
  }
  return e;
}

std::vector<BoundedParameter> bounded(const PlantDefinition& plant, const std::vector<std::string>& names) {
  std::vector<BoundedParameter> out;
  for (const auto& name : names) {
    const auto specs = plant.model->parameter_specs();
    const auto at = std::find_if(specs.begin(), specs.end(), [&](const ParameterSpec& s) { return s.name == name; });
    const auto index = static_cast<std::size_t>(at - specs.begin());
    const double start = plant.model->parameters()[index];
    out.push_back({.name = name, .index = index, .lo = at->min, .hi = at->max, .start = start, .scale = std::abs(start) > 0 ? std::abs(start) : 1.0});
  }
  return out;
}

std::vector<std::size_t> indices(const std::vector<BoundedParameter>& params) {
  std::vector<std::size_t> out;
  for (const auto& p : params) out.push_back(p.index);
  return out;
}

std::vector<double> starts(const std::vector<BoundedParameter>& params) {
  std::vector<double> out;
  for (const auto& p : params) out.push_back(p.start);
  return out;
}

// Per parameter: ‖J_sensitivity − J_central‖ / ‖J_central‖ of its column (its own units), central
// differences with step h in the optimiser's coordinate.
std::vector<double> column_errors(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params, double h) {
  EXPECT_TRUE(problem.has_sensitivities()) << problem.sensitivity_note();
  const std::vector<double> exact = residual_jacobian(problem, params, starts(params));
  const std::vector<double> central = central_difference_jacobian(problem, params, starts(params), h);
  const std::size_t np = params.size(), rows = problem.residual_count();
  std::vector<double> errors;
  for (std::size_t j = 0; j < np; ++j) {
    double diff = 0.0, norm = 0.0;
    for (std::size_t r = 0; r < rows; ++r) {
      diff += std::pow(exact[r * np + j] - central[r * np + j], 2);
      norm += std::pow(central[r * np + j], 2);
    }
    errors.push_back(std::sqrt(diff / norm));
  }
  return errors;
}

// The upper stopper moved to 150°, short of the top, so that gravity pulls the pendulum off it once the
// thrust drops (at the preset's 210° it is past the top and stays there): full thrust up to it (an impact,
// bounces of 0.3 of the speed each, then resting pressed against it), thrust off (the release, a fall
// through the bottom onto the lower stopper, bounces there), then steps, and up again.
const Values kStopperAt150{{"stopper_high_deg", 150.0}};

Schedule aeroshield_hybrid_schedule() {
  Schedule u;
  const auto hold = [&](double level, double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / u.dt)); ++k) u.levels.push_back(level);
  };
  hold(3.7, 2.0);
  hold(0.0, 2.5);
  hold(1.2, 1.5);
  hold(0.6, 1.0);
  hold(3.7, 1.5);
  hold(0.9, 1.5);
  return u;
}

const std::vector<std::string> kAeroShieldParams{"thrust_a", "gravity_b", "gravity_offset_e", "viscous_c", "coulomb_f", "motor_tau_s"};

// What central differences can be compared with (all measured). Their truncation is O(h²) in the step h
// (in the optimiser's coordinate: a relative h of a positive parameter), about 1e-8 of a column at the
// fit's h = 1e-4 on runs without events, where the two agree to 1e-9..1e-10. Events add:
// - RK4 bisects an event's instant to 1e-10 s, so a difference quotient sees it move in steps: noise of
//   about 1e-10 s · |ẋ| / 2h per event, falling as 1/h. Relative to a column it is large only for a
//   parameter whose effect is small: the Furuta's viscous terms and pendulum friction (torques 1e-4 of
//   the Coulomb ones), 1.3e-3..4.8e-3 at h = 1e-4 and at most 4.6e-4 at h = 1e-3, so the Furuta is
//   compared at h = 1e-3 (its strong parameters agree to 1e-5 there, 1e-6 at 1e-4).
// - A model's discrete decisions: whether a bounce on the AeroShield's stopper is captured (its rebound
//   under 0.05 rad/s) flips within ±1e-3 of gravity_b on the run below; a difference across it is no
//   derivative (1.2e-2 off at h = 1e-3, 1.4e-4 at 1e-4), so the AeroShield is compared at the fit's
//   own h = 1e-4.
// - The sensitivities move an event's instant by the exact solution's τ_p. RK4's run also depends on the
//   instant through where its steps fall after the restart there, an effect of the method's local error:
//   on the AeroShield's bounces, whose Coulomb friction switches within a fraction of a 1.43 ms step, it is
//   0.7e-4..2.3e-4 of a column, and it falls to 1e-6..6e-6 with a 0.1 ms step (the second test).
// A wrong jump (the instant's term left out) is off by 0.3..1 in every column.
constexpr double kJacobianTolerance = 1e-3;

TEST(Sensitivity, AeroShieldJacobianMatchesCentralDifferencesThroughImpactsCapturesAndReleases) {
  std::map<std::string, std::uint64_t> events;
  const IdentExperiment e =
      experiment("aeroshield", kStopperAt150, {{"thrust_a", 1.1}, {"coulomb_f", 0.9}}, aeroshield_hybrid_schedule(), {0.0, 0.0, 0.0}, {0}, &events);
  // The run goes through every event kind the model has, so the jumps are what is compared.
  for (const char* guard : {"impact_low", "impact_high", "release_high"}) EXPECT_GT(events[guard], 0u) << guard;
  const PlantDefinition plant = plant_with("aeroshield", kStopperAt150);
  const auto params = bounded(plant, kAeroShieldParams);
  OutputErrorProblem problem(plant, {e}, indices(params));
  const auto errors = column_errors(problem, params, kCentralDifferenceStepZ);
  for (std::size_t j = 0; j < params.size(); ++j) EXPECT_LT(errors[j], kJacobianTolerance) << params[j].name;
}

// The difference at the events is the method's, not the jump's: with RK4 steps of 0.1 ms (the preset's
// 1.43 ms resolves the bounces' friction switch poorly) it falls to 1e-6..6e-6 (measured), what central
// differences' own error on these runs is.
TEST(Sensitivity, AtEventsTheDifferenceFallsWithTheStepOfTheMethod) {
  const IdentExperiment e =
      experiment("aeroshield", kStopperAt150, {{"thrust_a", 1.1}, {"coulomb_f", 0.9}}, aeroshield_hybrid_schedule(), {0.0, 0.0, 0.0}, {0});
  PlantDefinition plant = plant_with("aeroshield", kStopperAt150);
  plant.integrator.rk4_step_s = 1e-4;
  const auto params = bounded(plant, kAeroShieldParams);
  OutputErrorProblem problem(plant, {e}, indices(params));
  const auto errors = column_errors(problem, params, kCentralDifferenceStepZ);
  for (std::size_t j = 0; j < params.size(); ++j) EXPECT_LT(errors[j], 3e-5) << params[j].name;
}

// Open-loop voltage steps from hanging at rest: the arm sticks and breaks away both ways, the pendulum
// swings and its friction sticks it near the ends of its swings.
TEST(Sensitivity, FurutaJacobianMatchesCentralDifferencesThroughStickAndSlip) {
  Schedule u;
  RandomSource rng(19);
  while (u.levels.size() < 800) {
    const double level = (rng.uniform01() < 0.5 ? -1.0 : 1.0) * rng.uniform(0.3, 0.8);
    for (int k = static_cast<int>(rng.uniform(10, 40)); k > 0; --k) u.levels.push_back(level);
  }
  std::map<std::string, std::uint64_t> events;
  const IdentExperiment e = experiment("furuta-seed000", {}, {{"torque_constant_nm_per_a", 1.1}, {"arm_coulomb_forward_nm", 0.85}}, u,
                                       {0.0, 0.0, std::numbers::pi, 0.0}, {0, 2}, &events);
  for (const char* guard : {"arm_stop", "arm_break_forward", "arm_break_reverse", "pendulum_stop"}) EXPECT_GT(events[guard], 0u) << guard;
  const PlantDefinition plant = load_plant("furuta-seed000");
  const auto params = bounded(plant, {"torque_constant_nm_per_a", "arm_coulomb_forward_nm", "arm_coulomb_reverse_nm", "arm_viscous_forward",
                                      "arm_viscous_reverse", "pendulum_viscous", "pendulum_coulomb_nm"});
  OutputErrorProblem problem(plant, {e}, indices(params));
  const auto errors = column_errors(problem, params, 1e-3);
  for (std::size_t j = 0; j < params.size(); ++j) EXPECT_LT(errors[j], kJacobianTolerance) << params[j].name;
}

// The structure terms of the model-structure study (off by default) are differentiated too, through
// the same coefficient struct: the deadband, the exponent and the motor's load at values away from their
// defaults, and the second-order motor's lead lag (aeroshield-motor2). Steps below the stoppers: no events,
// so the two agree to the central differences' own truncation (measured 8e-10..4e-7).
TEST(Sensitivity, StructureTermsAreDifferentiatedToo) {
  Schedule u;
  RandomSource rng(11);
  while (u.levels.size() < 1500) {
    const double level = rng.uniform(0.4, 1.3);
    for (int k = static_cast<int>(rng.uniform(30, 150)); k > 0; --k) u.levels.push_back(level);
  }
  const Values structure{{"thrust_deadband_v", 0.2}, {"thrust_exponent", 2.3}, {"motor_load_q", 0.3}};
  const IdentExperiment e = experiment("aeroshield", structure, {{"thrust_a", 1.1}}, u, {0.0, 0.0, 0.0}, {0});
  const PlantDefinition plant = plant_with("aeroshield", structure);
  const auto params = bounded(plant, {"thrust_a", "gravity_b", "motor_tau_s", "thrust_deadband_v", "thrust_exponent", "motor_load_q"});
  OutputErrorProblem problem(plant, {e}, indices(params));
  const auto errors = column_errors(problem, params, kCentralDifferenceStepZ);
  for (std::size_t j = 0; j < params.size(); ++j) EXPECT_LT(errors[j], 1e-5) << params[j].name;

  TempDir dir;
  nlohmann::json file = nlohmann::json::parse(std::ifstream(std::filesystem::path(source_dir()) / "fixtures" / "plants" / "aeroshield.json"));
  file["model"] = "aeroshield-motor2";
  file["params"]["motor_tau2_s"] = 0.02;
  std::ofstream(dir / "motor2.json") << file.dump();
  const PlantDefinition motor2 = load_plant((dir / "motor2.json").string());
  const IdentExperiment e2 = experiment((dir / "motor2.json").string(), {}, {{"motor_tau2_s", 1.5}}, u, {0.0, 0.0, 0.0, 0.0}, {0});
  const auto params2 = bounded(motor2, {"thrust_a", "motor_tau_s", "motor_tau2_s"});
  OutputErrorProblem problem2(motor2, {e2}, indices(params2));
  const auto errors2 = column_errors(problem2, params2, kCentralDifferenceStepZ);
  for (std::size_t j = 0; j < params2.size(); ++j) EXPECT_LT(errors2[j], 1e-5) << params2[j].name;
}

// The sensitivity plant's own states are the value part of its autodiff evaluation: the same operations
// as the model's double right-hand side, so the run the Jacobian is taken along is the residuals' run.
TEST(Sensitivity, TheModelStatesOfASensitivityRunAreThePlainRunBitForBit) {
  for (const std::string preset : {"aeroshield", "furuta-seed000"}) {
    const Values structure = preset == "aeroshield" ? kStopperAt150 : Values{};
    PlantDefinition a = plant_with(preset, structure), b = plant_with(preset, structure);
    const std::size_t n = a.model->state_specs().size();
    PlantSimulator plain(std::move(a.model), a.integrator);
    PlantSimulator carried(std::make_unique<SensitivityPlant>(std::move(b.model), std::vector<std::size_t>{0, 3}), b.integrator);
    std::vector<double> x0(n, 0.0), x0_carried(carried.model().state_specs().size(), 0.0);
    if (preset != "aeroshield") x0[2] = x0_carried[2] = std::numbers::pi;
    plain.reset(0.0, x0);
    carried.reset(0.0, x0_carried);
    const Schedule u = aeroshield_hybrid_schedule();
    std::size_t differing = 0;
    for (std::size_t k = 0; k < u.levels.size(); ++k) {
      const double t = static_cast<double>(k) * u.dt, level = preset == "aeroshield" ? u.levels[k] : 0.4 * u.levels[k] - 0.75;
      plain.advance_to(t);
      carried.advance_to(t);
      for (std::size_t i = 0; i < n; ++i) differing += plain.state()[i] != carried.state()[i];
      plain.set_inputs(std::vector<double>{level});
      carried.set_inputs(std::vector<double>{level});
    }
    EXPECT_EQ(differing, 0u) << preset;
    EXPECT_EQ(plain.event_counts(), carried.event_counts()) << preset;
    EXPECT_GT(std::accumulate(plain.event_counts().begin(), plain.event_counts().end(), std::uint64_t{0}), 5u) << preset;
  }
}

TEST(Sensitivity, SaysWhyWhereItFallsBackToCentralDifferences) {
  const IdentExperiment e = experiment("aeroshield", {}, {}, aeroshield_hybrid_schedule(), {0.0, 0.0, 0.0}, {0});
  {
    PlantDefinition plant = load_plant("aeroshield");
    plant.integrator.method = IntegratorMethod::cvode;
    OutputErrorProblem problem(plant, {e}, {0});
    EXPECT_FALSE(problem.has_sensitivities());
    EXPECT_NE(problem.sensitivity_note().find("integrates with cvode"), std::string::npos) << problem.sensitivity_note();
    EXPECT_STREQ(gradient_name(problem), "central-difference");
  }
  const PlantDefinition plant = load_plant("aeroshield");
  const auto restitution = bounded(plant, {"stopper_restitution"});
  OutputErrorProblem jump(plant, {e}, indices(restitution));
  EXPECT_FALSE(jump.has_sensitivities());
  EXPECT_NE(jump.sensitivity_note().find("does not differentiate stopper_restitution"), std::string::npos) << jump.sensitivity_note();
  IdentExperiment output = e;
  output.channels[0].is_state = false;  // the same angle read as the output theta_deg
  output.channels[0].signal = "theta_deg";
  OutputErrorProblem read_as_output(plant, {output}, {0});
  EXPECT_NE(read_as_output.sensitivity_note().find("is an output"), std::string::npos) << read_as_output.sensitivity_note();
  // A model without sensitivities (Balboa) says so by name.
  const PlantDefinition balboa = load_plant("balboa-seed002");
  EXPECT_NE(SensitivityPlant::sensitivity_unavailable(*balboa.model, std::vector<std::size_t>{0}).find("provides no parameter sensitivities"),
            std::string::npos);
}

// Both Jacobians lead Levenberg–Marquardt to the same optimum: a perturbed unit's values come back the
// same either way, within a thousandth of their standard errors.
TEST(Sensitivity, TheFitGivesTheSameAnswerWithEitherJacobian) {
  Schedule u;
  RandomSource rng(7);
  while (u.levels.size() < 2000) {
    const double level = rng.uniform(0.6, 2.6);
    for (int k = static_cast<int>(rng.uniform(30, 150)); k > 0; --k) u.levels.push_back(level);
  }
  IdentExperiment e = experiment("aeroshield", {}, {{"thrust_a", 1.2}, {"gravity_b", 0.85}, {"viscous_c", 1.2}, {"coulomb_f", 0.85}, {"motor_tau_s", 1.2}},
                                 u, {0.0, 0.0, 0.0}, {0});
  // Sensor noise (seeded), so that the optimum has a residual and the standard errors a size.
  for (double& y : e.channels[0].values) y += 0.005 * rng.normal();
  const PlantDefinition plant = load_plant("aeroshield");
  const auto params = bounded(plant, kAeroShieldParams);
  FitSettings settings;
  settings.starts = 2;
  OutputErrorProblem exact(plant, {e}, indices(params));
  OutputErrorProblem central(plant, {e}, indices(params));
  central.drop_sensitivities("test");
  const FitResult a = fit_output_error(exact, params, settings);
  const FitResult b = fit_output_error(central, params, settings);
  EXPECT_EQ(a.gradient, "sensitivity");
  EXPECT_EQ(b.gradient, "central-difference");
  for (std::size_t j = 0; j < params.size(); ++j) {
    EXPECT_NEAR(a.value[j], b.value[j], 1e-3 * a.std_error[j]) << params[j].name;
    EXPECT_NEAR(a.std_error[j], b.std_error[j], 1e-3 * a.std_error[j]) << params[j].name;
  }
  EXPECT_NEAR(a.cost, b.cost, 1e-9 * b.cost);
  // The sensitivities replace 2 simulations per parameter with one sensitivity run per Jacobian.
  EXPECT_LT(exact.simulations(), central.simulations());
  EXPECT_GT(exact.sensitivity_simulations(), 0u);
}

}  // namespace
}  // namespace hilbench::test

