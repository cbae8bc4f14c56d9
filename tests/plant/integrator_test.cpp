// The integrator backends: CVODE and RK4 agree with each other on a driven run, CVODE's Jacobian is the
// exact derivative, and every backend (CVODE, ARKODE ERK, RK4) reproduces a known solution, locates guard
// events where they are, treats a guard left at zero by its event as no crossing, and restarts exactly at
// every input change. The known solutions come from a linear oscillator with a wall (OscillatorModel).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aeroshield_fixture.hpp"
#include "core/config_error.hpp"
#include "plant/integrator.hpp"

namespace hilbench::test {
namespace {

TEST(Integrators, CvodeAndRk4AgreeOnADrivenRun) {
  IntegratorSettings rk4;
  rk4.method = IntegratorMethod::rk4;
  rk4.rk4_step_s = 2e-4;
  auto a = make_aeroshield({}, tight_cvode());
  auto b = make_aeroshield({}, rk4);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> u{(k / 100) % 2 ? 2.5 : 1.0};
    a->set_inputs(u);
    b->set_inputs(u);
    a->advance_to((k + 1) * 0.01);
    b->advance_to((k + 1) * 0.01);
    worst = std::max(worst, std::abs(a->state()[0] - b->state()[0]));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(Integrators, AutodiffJacobianMatchesFiniteDifferences) {
  auto sim = make_aeroshield({{"sticky_ks", 0.3}, {"air_ka", 0.02}});
  const PlantModel& model = sim->model();
  const std::vector<double> x{0.7, -1.3, 1.9};
  const std::vector<double> u{2.0}, d{0.0};
  const std::vector<int> mode{0};
  const EvalContext ctx{0.0, u, d, mode};
  std::vector<double> jac(9), f0(3), f1(3);
  model.jacobian(ctx, x, jac);
  for (std::size_t c = 0; c < 3; ++c) {
    std::vector<double> xp = x, xm = x;
    const double h = 1e-6;
    xp[c] += h;
    xm[c] -= h;
    model.derivatives(ctx, xp, f1);
    model.derivatives(ctx, xm, f0);
    for (std::size_t r = 0; r < 3; ++r) {
      EXPECT_NEAR(jac[r * 3 + c], (f1[r] - f0[r]) / (2 * h), 1e-5) << "d f" << r << " / d x" << c;
    }
  }
}

// x'' = -w^2 x + u, with a wall at x = `wall` hit from above (guard g = x - wall, falling): the impact
// reverses the velocity with restitution `restitution` (a guard event that jumps the state, like a
// stopper). Every solution piece is a shifted sinusoid, so positions, velocities and event times are known
// exactly. The wall can be switched off (a very low wall).
class OscillatorModel final : public PlantModel {
 public:
  static constexpr double w = 2.0 * std::numbers::pi;  // 1 Hz
  double wall = -1e9;
  double restitution = 0.5;
  mutable std::vector<double> event_times;  // every impact, in order
  mutable double last_impact_speed = 0.0;

  [[nodiscard]] std::string model_name() const override { return "oscillator"; }
  [[nodiscard]] std::span<const SignalSpec> state_specs() const override { return kStates; }
  [[nodiscard]] std::span<const SignalSpec> input_specs() const override { return kInputs; }
  [[nodiscard]] std::span<const SignalSpec> disturbance_specs() const override { return {}; }
  [[nodiscard]] std::span<const SignalSpec> output_specs() const override { return {}; }
  [[nodiscard]] std::span<const ParameterSpec> parameter_specs() const override { return {}; }
  [[nodiscard]] ParameterSet& parameters() override { return params_; }
  [[nodiscard]] const ParameterSet& parameters() const override { return params_; }
  void derivatives(const EvalContext& ctx, std::span<const double> x, std::span<double> xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -w * w * x[0] + ctx.u[0];
  }
  void jacobian(const EvalContext&, std::span<const double>, std::span<double> jac) const override {
    jac[0] = 0.0, jac[1] = 1.0, jac[2] = -w * w, jac[3] = 0.0;
  }
  [[nodiscard]] std::span<const GuardSpec> guard_specs() const override { return kGuards; }
  void guards(const EvalContext&, std::span<const double> x, std::span<double> g) const override { g[0] = x[0] - wall; }
  bool on_event(std::size_t, EvalContext& ctx, std::span<double> x, std::span<int>) const override {
    event_times.push_back(ctx.t);
    last_impact_speed = x[1];
    x[0] = wall;  // exactly on the wall: the guard is zero when integration restarts
    x[1] = -restitution * x[1];
    return true;
  }
  void outputs(const EvalContext&, std::span<const double>, std::span<double>) const override {}
  [[nodiscard]] double mechanical_energy(std::span<const double> x) const override {
    return 0.5 * x[1] * x[1] + 0.5 * w * w * x[0] * x[0];
  }

 private:
  static inline const std::array<SignalSpec, 2> kStates{{{"x", "m", ""}, {"v", "m/s", ""}}};
  static inline const std::array<SignalSpec, 1> kInputs{{{"u", "m/s^2", ""}}};
  static inline const std::array<GuardSpec, 1> kGuards{{{"wall", -1}}};
  ParameterSet params_;
};

// Each backend at settings accurate enough for the tolerances below (a wrong backend misses them by far).
IntegratorSettings accurate_settings(IntegratorMethod method) {
  IntegratorSettings s;
  s.method = method;
  s.rtol = 1e-10, s.atol = 1e-12, s.max_step_s = 0.01;
  s.arkode_rtol = 1e-10, s.arkode_atol = 1e-12, s.arkode_max_step_s = 0.01;
  s.rk4_step_s = 1e-3;
  return s;
}

struct Oscillator {
  OscillatorModel* model;  // owned by sim
  std::unique_ptr<PlantSimulator> sim;
};

Oscillator make_oscillator(IntegratorMethod method, double wall) {
  auto model = std::make_unique<OscillatorModel>();
  model->wall = wall;
  OscillatorModel* raw = model.get();
  return {raw, std::make_unique<PlantSimulator>(std::move(model), accurate_settings(method))};
}

class BackendTest : public ::testing::TestWithParam<IntegratorMethod> {};

TEST_P(BackendTest, ReproducesTheFreeOscillation) {
  auto osc = make_oscillator(GetParam(), -1e9);
  osc.sim->reset(0.0, std::vector<double>{1.0, 0.0});
  double worst_x = 0.0, worst_v = 0.0;
  for (int k = 1; k <= 1000; ++k) {  // 10 s, ten periods, sampled every 10 ms
    const double t = k * 0.01;
    osc.sim->advance_to(t);
    worst_x = std::max(worst_x, std::abs(osc.sim->state()[0] - std::cos(OscillatorModel::w * t)));
    worst_v = std::max(worst_v, std::abs(osc.sim->state()[1] + OscillatorModel::w * std::sin(OscillatorModel::w * t)));
  }
  EXPECT_LT(worst_x, 1e-7);
  EXPECT_LT(worst_v, 1e-6);
  EXPECT_EQ(osc.sim->integrator_stats().restarts, 1u) << "no input changed: one start, no restart";
  EXPECT_GT(osc.sim->integrator_stats().steps, 0u);
  EXPECT_GT(osc.sim->integrator_stats().rhs_evaluations, osc.sim->integrator_stats().steps);
}

TEST_P(BackendTest, LocatesTheWallAndBouncesExactly) {
  // From x = 1 at rest, the wall at x = 0 is reached at t1 = T/4 with speed -w; the rebound leaves at
  // +w/2, so x = (1/2) sin(w (t - t1)) until it is back at the wall at t2 = t1 + T/2 with speed -w/2, and
  // after that x = (1/4) sin(w (t - t2)).
  auto osc = make_oscillator(GetParam(), 0.0);
  osc.sim->reset(0.0, std::vector<double>{1.0, 0.0});
  const double w = OscillatorModel::w;
  const double t1 = 0.25, t2 = 0.75;
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {  // 1 s in 10 ms samples; events fall between samples
    const double t = k * 0.01 + 0.003;
    osc.sim->advance_to(t);
    const double exact = t < t1 ? std::cos(w * t) : t < t2 ? 0.5 * std::sin(w * (t - t1)) : 0.25 * std::sin(w * (t - t2));
    worst = std::max(worst, std::abs(osc.sim->state()[0] - exact));
  }
  ASSERT_EQ(osc.model->event_times.size(), 2u) << "two impacts; the guard left at zero by each is no crossing";
  EXPECT_NEAR(osc.model->event_times[0], t1, 1e-8);
  EXPECT_NEAR(osc.model->event_times[1], t2, 1e-8);
  EXPECT_NEAR(osc.model->last_impact_speed, -0.5 * w, 1e-6);
  EXPECT_EQ(osc.sim->event_count("wall"), 2u);
  EXPECT_LT(worst, 1e-7);
}

TEST_P(BackendTest, RestartsExactlyAtEveryInputChange) {
  // u changes every 10 ms; over each hold x = u/w^2 + A cos(w s) + B sin(w s) exactly, so the exact state
  // is propagated from sample to sample alongside. A backend that kept the previous input, or did not
  // restart from the current state, is off by far more than the tolerance.
  auto osc = make_oscillator(GetParam(), -1e9);
  osc.sim->reset(0.0, std::vector<double>{0.0, 0.0});
  const double w = OscillatorModel::w, dt = 0.01;
  double x = 0.0, v = 0.0, worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double u = 40.0 * std::sin(0.37 * k) + ((k / 25) % 2 ? 15.0 : -15.0);
    osc.sim->set_inputs(std::vector<double>{u});
    osc.sim->advance_to((k + 1) * dt);
    const double a = x - u / (w * w), b = v / w;
    x = u / (w * w) + a * std::cos(w * dt) + b * std::sin(w * dt);
    v = -a * w * std::sin(w * dt) + b * w * std::cos(w * dt);
    worst = std::max(worst, std::abs(osc.sim->state()[0] - x));
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(osc.sim->integrator_stats().restarts, 500u) << "one (re)start per new input";
}

TEST_P(BackendTest, ReportsTheStateBetweenStepsAndRestartsFromIt) {
  // A host's timeline: the input changes at irregular instants that fall between RK4 steps, and the state
  // is read once in between without a change (a sensor sample). RK4 takes its step past such a sample and
  // interpolates the state there; a restart at an interpolated instant starts from that state.
  auto osc = make_oscillator(GetParam(), -1e9);
  osc.sim->reset(0.0, std::vector<double>{0.0, 0.0});
  const double w = OscillatorModel::w;
  double t = 0.0, x = 0.0, v = 0.0, worst = 0.0;
  const auto propagate = [&](double u, double to) {  // the exact solution over a hold of u
    const double dt = to - t, a = x - u / (w * w), b = v / w;
    x = u / (w * w) + a * std::cos(w * dt) + b * std::sin(w * dt);
    v = -a * w * std::sin(w * dt) + b * w * std::cos(w * dt);
    t = to;
  };
  for (int k = 0; k < 300; ++k) {
    const double u = 40.0 * std::sin(0.37 * k);
    const double change = 0.01 * (k + 1) + 0.0004 * (k % 3), sample = change - 0.00663;
    osc.sim->set_inputs(std::vector<double>{u});
    osc.sim->advance_to(sample);
    propagate(u, sample);
    worst = std::max(worst, std::abs(osc.sim->state()[0] - x));
    osc.sim->advance_to(change);
    propagate(u, change);
    worst = std::max(worst, std::abs(osc.sim->state()[0] - x));
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(osc.sim->integrator_stats().restarts, 300u);
}

TEST_P(BackendTest, StatisticsAccumulateAcrossRestarts) {
  auto osc = make_oscillator(GetParam(), -1e9);
  osc.sim->reset(0.0, std::vector<double>{1.0, 0.0});
  std::uint64_t steps = 0, rhs = 0;
  for (int k = 0; k < 20; ++k) {
    osc.sim->set_inputs(std::vector<double>{k % 2 ? 1.0 : -1.0});
    osc.sim->advance_to((k + 1) * 0.05);
    const IntegratorStats s = osc.sim->integrator_stats();
    EXPECT_GT(s.steps, steps) << k;
    EXPECT_GT(s.rhs_evaluations, rhs) << k;
    steps = s.steps, rhs = s.rhs_evaluations;
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, BackendTest,
                         ::testing::Values(IntegratorMethod::cvode, IntegratorMethod::arkode, IntegratorMethod::rk4),
                         [](const auto& info) { return std::string(integrator_method_name(info.param)); });

TEST(Integrators, ArkodeIsSelectedByThePlantFileAndItsSettingsRoundTrip) {
  const nlohmann::json j = {{"method", "arkode"}, {"arkode_rtol", 1e-7}, {"arkode_atol", 1e-9},
                            {"arkode_max_step_s", 0.02}, {"arkode_table", "ARKODE_CASH_KARP_6_4_5"}};
  const IntegratorSettings s = parse_integrator_settings(j, "integrator");
  EXPECT_EQ(s.method, IntegratorMethod::arkode);
  EXPECT_EQ(s.arkode_rtol, 1e-7);
  EXPECT_EQ(s.arkode_atol, 1e-9);
  EXPECT_EQ(s.arkode_max_step_s, 0.02);
  EXPECT_EQ(s.arkode_table, "ARKODE_CASH_KARP_6_4_5");
  const IntegratorSettings back = parse_integrator_settings(to_json(s), "integrator");
  EXPECT_EQ(to_json(back), to_json(s));
  EXPECT_EQ(parse_integrator_method("arkode", "--integrator"), IntegratorMethod::arkode);
  EXPECT_EQ(describe(s), "ARKODE ERK CASH_KARP_6_4_5 rtol 1e-07 atol 1e-09 max step 20 ms");
}

TEST(Integrators, AnUnknownButcherTableIsAConfigErrorNamingTheChoices) {
  try {
    (void)parse_integrator_settings({{"method", "arkode"}, {"arkode_table", "ARKODE_EULER"}}, "p.json: integrator");
    FAIL() << "accepted an unknown table";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("p.json: integrator.arkode_table: unknown explicit Butcher table \"ARKODE_EULER\""), std::string::npos) << m;
    EXPECT_NE(m.find("ARKODE_DORMAND_PRINCE_7_4_5"), std::string::npos) << m;
  }
  EXPECT_THROW((void)parse_integrator_settings({{"arkode_rtol", 0.0}}, "i"), ConfigError);
}

TEST(Integrators, ArkodeMatchesTheTightCvodeOnTheAeroShield) {
  // The real model, driven: a new input every 10 ms (a restart each), through the motor lag and friction.
  IntegratorSettings ark;
  ark.method = IntegratorMethod::arkode;
  auto a = make_aeroshield({}, tight_cvode());
  auto b = make_aeroshield({}, ark);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> u{1.8 + 0.7 * std::sin(0.05 * k) + ((k / 100) % 2 ? 0.3 : 0.0)};
    a->set_inputs(u);
    b->set_inputs(u);
    a->advance_to((k + 1) * 0.01);
    b->advance_to((k + 1) * 0.01);
    worst = std::max(worst, std::abs(a->state()[0] - b->state()[0]));
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(b->event_counts(), a->event_counts()) << "the same stopper contacts";
  std::uint64_t events = 0;
  for (const auto n : b->event_counts()) events += n;
  EXPECT_EQ(b->integrator_stats().restarts, 1000u + events) << "one restart per input, one per event";
}

}  // namespace
}  // namespace hilbench::test
