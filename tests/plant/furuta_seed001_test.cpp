// furuta-seed001 against the numbers of its report (docs/reference/seed_001.md): the linear model and Table 3's
// LQR (through the real `hilbench lqr`), the 9 ms Simulink sample-time limit, the α̇-kick residual, the identification
// experiments' friction and swing period, stick/break-away, the LQR balance at 100 Hz for both presets,
// and `hilbench serve --plant furuta-seed001` over a real pty.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>

#include <nlohmann/json.hpp>

#include "control_math/continuous_lqr.hpp"
#include "plant/analysis/linearization.hpp"
#include "plant/analysis/operating_point_lookup.hpp"
#include "plant/models/furuta_encoder.hpp"
#include "plant/plant_definition.hpp"
#include "plant/plant_simulator.hpp"
#include "support/run_process.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr double pi = std::numbers::pi;
const std::string kTable = "furuta-seed001";
const std::string kSimulink = "furuta-seed001-simulink";
using Overrides = std::map<std::string, double>;

// Table 3's gains, u = −K x with the report's B (designed on motor torque T, N m per rad or rad/s).
const std::vector<double> kReportK{-0.01, -0.05, -4.07, -1.03};

PlantDefinition load(const std::string& preset, const Overrides& overrides = {}) {
  PlantDefinition def = load_plant(preset);
  for (const auto& [name, value] : overrides) def.model->parameters().set(name, value);
  def.model->parameters_changed();
  return def;
}

std::unique_ptr<PlantSimulator> make_sim(const std::string& preset, const Overrides& overrides = {}) {
  PlantDefinition def = load(preset, overrides);
  return std::make_unique<PlantSimulator>(std::move(def.model), def.integrator);
}

LinearModel linearize_preset(const std::string& preset, const std::string& input, const Overrides& overrides = {},
                             const std::string& at = "upright") {
  const PlantDefinition def = load(preset, overrides);
  const OperatingPoint point = find_operating_point(*def.model, at, "--at");
  EXPECT_LT(equilibrium_residual(*def.model, point), 1e-12);
  return linearize(*def.model, point, select_input_channels(*def.model, input, "--input"));
}

void expect_within(double got, double want, double fraction, const std::string& what) {
  EXPECT_NEAR(got, want, std::abs(want) * fraction) << what << ": got " << got << ", reference " << want;
}

nlohmann::json run_json(const std::vector<std::string>& args) {
  const ProcessResult r = run_hilbench(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
}

std::vector<double> cli_gains(const std::string& preset, const std::vector<std::string>& extra) {
  std::vector<std::string> args{"lqr", "--plant", preset, "--Q", "0.01,0.1,1000,100", "--R", "100", "--at", "upright"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto j = run_json(args);
  if (!j.contains("K")) return {};
  return j["K"][0].get<std::vector<double>>();
}

// Spectral radius of the sampled loop Φ − ΓK (zero-order hold, no computational delay).
double zoh_spectral_radius(const LinearModel& lin, const std::vector<double>& k, double period) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(5, 5);
  m.topLeftCorner(4, 4) = lin.A;
  m.topRightCorner(4, 1) = lin.B;
  const Eigen::MatrixXd e = (m * period).exp();
  const Eigen::RowVector4d gain(k[0], k[1], k[2], k[3]);
  const Eigen::MatrixXd closed = e.topLeftCorner(4, 4) - e.topRightCorner(4, 1) * gain;
  return closed.eigenvalues().cwiseAbs().maxCoeff();
}

enum class Channel { torque, volts };

// How the controller sees the rig: the true state, or as a host does over the protocol — the two
// counters (zeroed hanging, x4), α wrapped as the report's LabVIEW code does, velocities by backward
// differences, and the command computed from packet k applied at k+1 (one period of delay).
enum class Sensing { state, host };

struct LoopRun {
  double max_abs_alpha = 0.0;      // over the whole run
  double max_abs_alpha_late = 0.0; // over the last second
  double final_theta = 0.0;
  double max_abs_u = 0.0;
  bool fell = false;               // |α| ever beyond 0.5 rad
};

LoopRun run_state_feedback(PlantSimulator& sim, const std::vector<double>& k, std::vector<double> x0, double period,
                           double duration, Channel channel, Sensing sensing = Sensing::state) {
  sim.reset(0.0, x0);
  const QuadratureEncoder theta_enc{sim.model().parameters().get("theta_counts_per_turn"), 0.0, 1};
  const QuadratureEncoder alpha_enc{sim.model().parameters().get("alpha_counts_per_turn"), pi, 1};
  LoopRun run;
  const int steps = static_cast<int>(duration / period + 0.5);
  double prev_theta = 0.0, prev_alpha = 0.0, pending = 0.0;
  for (int i = 0; i < steps; ++i) {
    const auto x = sim.state();
    std::array<double, 4> seen{x[0], x[1], x[2], x[3]};
    if (sensing == Sensing::host) {
      const double th = theta_enc.count(x[0]) * theta_enc.resolution_rad();
      double al = pi + alpha_enc.count(x[2]) * alpha_enc.resolution_rad();
      al -= 2.0 * pi * std::floor((al + pi) / (2.0 * pi));
      if (i == 0) prev_theta = th, prev_alpha = al;
      seen = {th, (th - prev_theta) / period, al, (al - prev_alpha) / period};
      prev_theta = th;
      prev_alpha = al;
    }
    double u = 0.0;
    for (std::size_t j = 0; j < 4; ++j) u -= k[j] * seen[j];
    if (sensing == Sensing::host) std::swap(u, pending);
    const double alpha = std::abs(x[2]);
    run.max_abs_alpha = std::max(run.max_abs_alpha, alpha);
    if (i * period >= duration - 1.0) run.max_abs_alpha_late = std::max(run.max_abs_alpha_late, alpha);
    run.fell = run.fell || alpha > 0.5;
    run.max_abs_u = std::max(run.max_abs_u, std::abs(u));
    if (run.fell) break;
    if (channel == Channel::torque) sim.set_disturbances(std::vector<double>{u, 0.0});
    else sim.set_inputs(std::vector<double>{u});
    sim.advance_to((i + 1) * period);
  }
  run.final_theta = sim.state()[0];
  return run;
}

// ---------------------------------------------------------------- linear model (§3)

TEST(FurutaSeed001, Table2LinearisesToTheReportsStateSpace) {
  // §3.1 (a): Table 2 with the physical inertia axes, without the rotor (the report's C1 omits J_m).
  const LinearModel lin = linearize_preset(kTable, "arm_torque_nm", {{"motor_inertia_kg_m2", 0.0}});
  EXPECT_EQ(lin.states, (std::vector<std::string>{"theta_rad", "theta_dot_rad_s", "alpha_rad", "alpha_dot_rad_s"}));
  const double a2[4] = {0, 0, -44.773, 0.14976}, a4[4] = {0, 0, 137.721, -0.46065};
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(lin.A(1, c), a2[c], 1e-4 * std::max(1.0, std::abs(a2[c]))) << c;
    EXPECT_NEAR(lin.A(3, c), a4[c], 1e-4 * std::max(1.0, std::abs(a4[c]))) << c;
    EXPECT_NEAR(lin.A(0, c), c == 1 ? 1.0 : 0.0, 1e-12);
    EXPECT_NEAR(lin.A(2, c), c == 3 ? 1.0 : 0.0, 1e-12);
  }
  expect_within(lin.B(1, 0), 485.81, 1e-4, "B2");
  expect_within(lin.B(3, 0), -713.12, 1e-4, "B4");
  const auto poles = sorted_eigenvalues(lin.A);
  expect_within(poles[0].real(), -11.968, 1e-4, "stable pole");
  EXPECT_NEAR(poles[1].real(), 0.0, 1e-9);
  EXPECT_NEAR(poles[2].real(), 0.0, 1e-9);
  expect_within(poles[3].real(), 11.507, 1e-4, "unstable pole");
  // The preset adds the rotor (J_m = 8.5e-6): poles move by 0.1 %.
  const auto preset = sorted_eigenvalues(linearize_preset(kTable, "arm_torque_nm").A);
  expect_within(preset[0].real(), -11.968, 2e-3, "preset stable pole");
  expect_within(preset[3].real(), 11.507, 2e-3, "preset unstable pole");
}

TEST(FurutaSeed001, SimulinkPresetLinearisesToTheCodesEffectiveModel) {
  // §3.1 (c): what Listings 2–3 linearise to (C1 with i2(2,2), C3 = m2 L21² + i2(1,1), B_α = 1.3985e-4).
  const LinearModel lin = linearize_preset(kSimulink, "arm_torque_nm");
  const double a2[4] = {0, 0, -15.952, 0.034941}, a4[4] = {0, 0, 59.062, -0.12937};
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(lin.A(1, c), a2[c], 2e-4 * std::max(1.0, std::abs(a2[c]))) << c;
    EXPECT_NEAR(lin.A(3, c), a4[c], 2e-4 * std::max(1.0, std::abs(a4[c]))) << c;
  }
  expect_within(lin.B(1, 0), 271.71, 2e-4, "B2");
  expect_within(lin.B(3, 0), -249.85, 2e-4, "B4");
  const auto poles = sorted_eigenvalues(lin.A);
  expect_within(poles[0].real(), -7.750, 2e-4, "stable pole");
  expect_within(poles[3].real(), 7.621, 2e-4, "unstable pole");
}

TEST(FurutaSeed001, CommandVoltageInputIsTorqueTimesKaKt) {
  const LinearModel torque = linearize_preset(kTable, "arm_torque_nm");
  const LinearModel volts = linearize_preset(kTable, "");
  EXPECT_EQ(volts.inputs, (std::vector<std::string>{"v_cmd"}));
  EXPECT_NEAR(volts.B(1, 0), torque.B(1, 0) * 1.0 * 0.0424, 1e-6);
  EXPECT_NEAR(volts.B(3, 0), torque.B(3, 0) * 1.0 * 0.0424, 1e-6);
  // K_a is configurable: 2 A/V doubles the torque per volt.
  const LinearModel doubled = linearize_preset(kTable, "", {{"driver_gain_a_per_v", 2.0}});
  EXPECT_NEAR(doubled.B(1, 0), 2.0 * volts.B(1, 0), 1e-6);
  EXPECT_NEAR(doubled.D(2, 0), 2.0, 1e-9) << "motor current per volt";
}

// ---------------------------------------------------------------- LQR (§4.1, Table 3)

TEST(FurutaSeed001, LqrCliReproducesTable3OnTable2) {
  // The report designs on motor torque with the state [θ, θ̇, α, α̇]: `--input arm_torque_nm`.
  const auto k = cli_gains(kTable, {"--input", "arm_torque_nm"});
  ASSERT_EQ(k.size(), 4u);
  const double report[] = {0.01, 0.05, 4.07, 1.03};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT(k[i], 0.0) << "MATLAB's sign: u = -K x with the report's B";
    expect_within(std::abs(k[i]), report[i], 0.03, "|K" + std::to_string(i + 1) + "|");
  }
  // [derived] −[0.0100, 0.0509, 4.097, 1.040]; the rotor adds < 0.05 %.
  expect_within(k[0], -0.0100, 1e-3, "K1 = sqrt(Q1/R)");
  expect_within(k[1], -0.0509, 2e-3, "K2");
  expect_within(k[2], -4.097, 2e-3, "K3");
  expect_within(k[3], -1.040, 2e-3, "K4");
  std::cout << "[seed001] Table 2 LQR (torque): K = [" << k[0] << ", " << k[1] << ", " << k[2] << ", " << k[3] << "]\n";
}

TEST(FurutaSeed001, SimulinkPresetGivesTheCodesGainsNotTable3) {
  // [derived] case (c): −[0.0100, 0.0512, 4.149, 1.072]: |K4| is 4 % off Table 3, so Table 3 came
  // from the Table 2 parameters.
  const auto k = cli_gains(kSimulink, {"--input", "arm_torque_nm"});
  ASSERT_EQ(k.size(), 4u);
  expect_within(k[1], -0.0512, 3e-3, "K2");
  expect_within(k[2], -4.149, 2e-3, "K3");
  expect_within(k[3], -1.072, 2e-3, "K4");
  EXPECT_GT(std::abs(k[3]) / 1.03 - 1.0, 0.03);
}

TEST(FurutaSeed001, ReportGainsClosedLoopPoles) {
  // [derived] with Table 3's gains (u = +K_rep x): −706.8, −3.16, −0.366 ± 0.150j (case (a)) and
  // −239.9, −3.24, −0.364 ± 0.152j (case (c)); the fast pole is what limits the sample period.
  const struct { std::string preset; Overrides o; double fast, real, pair, pair_im; } cases[] = {
      {kTable, {{"motor_inertia_kg_m2", 0.0}}, -706.8, -3.16, -0.366, 0.150},
      {kSimulink, {}, -239.9, -3.24, -0.364, 0.152}};
  for (const auto& c : cases) {
    const LinearModel lin = linearize_preset(c.preset, "arm_torque_nm", c.o);
    const Eigen::RowVector4d k(kReportK[0], kReportK[1], kReportK[2], kReportK[3]);
    const auto poles = sorted_eigenvalues(lin.A - lin.B * k);
    expect_within(poles[0].real(), c.fast, 2e-3, c.preset + " fast pole");
    expect_within(poles[1].real(), c.real, 5e-3, c.preset + " real pole");
    expect_within(poles[2].real(), c.pair, 5e-3, c.preset + " pair");
    expect_within(std::abs(poles[2].imag()), c.pair_im, 1e-2, c.preset + " pair");
  }
}

// ---------------------------------------------------------------- sample-time limits (§7)

TEST(FurutaSeed001, SimulinkPresetLosesBalanceAt9msLinearCheck) {
  // [derived] ZOH loop with Table 3's gains: case (c) stable up to 8 ms, unstable at 9 ms (ρ = 1.197);
  // Table 2 already at 3 ms (ρ ≈ 1.13): only the code's parameters reproduce the report's 9 ms.
  const LinearModel code = linearize_preset(kSimulink, "arm_torque_nm");
  for (int ms = 1; ms <= 8; ++ms) EXPECT_LT(zoh_spectral_radius(code, kReportK, ms * 1e-3), 1.0) << ms << " ms";
  expect_within(zoh_spectral_radius(code, kReportK, 9e-3), 1.197, 3e-3, "rho at 9 ms");
  const LinearModel table = linearize_preset(kTable, "arm_torque_nm", {{"motor_inertia_kg_m2", 0.0}});
  EXPECT_LT(zoh_spectral_radius(table, kReportK, 2e-3), 1.0);
  expect_within(zoh_spectral_radius(table, kReportK, 3e-3), 1.131, 5e-3, "Table 2 rho at 3 ms");
}

TEST(FurutaSeed001, SimulinkPresetLosesBalanceAt9msNonlinear) {
  // §7: "initialised with α as 0.001 radians ... fails to balance when the loop cycle time is set at
  // 9ms". Nonlinear model, friction on, Table 3's torque gains sampled and held.
  for (const int ms : {8, 9}) {
    auto sim = make_sim(kSimulink);
    const LoopRun run = run_state_feedback(*sim, kReportK, {0.0, 0.0, 0.001, 0.0}, ms * 1e-3, 10.0, Channel::torque);
    std::cout << "[seed001] Simulink preset, " << ms << " ms: max |alpha| " << run.max_abs_alpha << " rad"
              << (run.fell ? " (fell)" : "") << "\n";
    if (ms == 8) {
      EXPECT_FALSE(run.fell);
      EXPECT_LT(run.max_abs_alpha, 0.01) << "balanced at 8 ms";
    } else {
      EXPECT_TRUE(run.fell) << "9 ms: the pendulum falls";
    }
  }
}

TEST(FurutaSeed001, Table2BalancesFromHalfARadianAtTheSimulinkRate) {
  // Figure 9: from α0 = 0.5 rad the Table 3 gains balance (1 ms Simulink step, torque, no saturation).
  auto sim = make_sim(kTable);
  const LoopRun run = run_state_feedback(*sim, kReportK, {0.0, 0.0, 0.5, 0.0}, 1e-3, 10.0, Channel::torque);
  EXPECT_FALSE(run.fell);
  EXPECT_LT(run.max_abs_alpha_late, 0.01);
  // ... and at 3 ms the same gains no longer do (ρ > 1 above): the fast pole, not the plant, limits it.
  auto slow = make_sim(kTable);
  EXPECT_TRUE(run_state_feedback(*slow, kReportK, {0.0, 0.0, 0.001, 0.0}, 3e-3, 10.0, Channel::torque).fell);
}

TEST(FurutaSeed001, VelocityKickLeavesTheNonlinearResidualOscillation) {
  // Figure 10: balanced with Table 3's gains (1 ms, torque), α̇ kicked by 0.25 rad/s at 5 s: the linear
  // model settles, the nonlinear one "shows oscillations around α equal to 0 with amplitude of 0.005
  // radians". Here that residual is the pendulum's Coulomb friction (a slow stick-slip cycle about 0,
  // ≈0.0058 rad); without it the kick dies out.
  for (const std::string& preset : {kTable, kSimulink}) {
    for (const bool coulomb : {true, false}) {
      auto sim = make_sim(preset, coulomb ? Overrides{} : Overrides{{"pendulum_coulomb_nm", 0.0}});
      sim->reset(0.0, std::vector<double>{0.0, 0.0, 0.0, 0.0});
      double late_max = 0.0, late_min = 0.0;
      for (int i = 0; i < 20000; ++i) {
        if (i == 5000) {
          std::vector<double> x(sim->state().begin(), sim->state().end());
          x[3] += 0.25;
          sim->edit_state(x);
        }
        const auto x = sim->state();
        if (i >= 10000) late_max = std::max(late_max, x[2]), late_min = std::min(late_min, x[2]);
        double u = 0.0;
        for (std::size_t j = 0; j < 4; ++j) u -= kReportK[j] * x[j];
        sim->set_disturbances(std::vector<double>{u, 0.0});
        sim->advance_to((i + 1) * 1e-3);
      }
      const double amplitude = std::max(late_max, -late_min);
      std::cout << "[seed001] " << preset << (coulomb ? "" : " (no pendulum Coulomb)")
                << ": alpha over 10-20 s in [" << late_min << ", " << late_max << "] rad\n";
      if (coulomb) {
        EXPECT_NEAR(amplitude, 0.005, 0.0015) << preset;
        EXPECT_LT(late_min, 0.0) << preset << ": about 0, both signs";
        EXPECT_GT(late_max, 0.0) << preset;
      } else {
        EXPECT_LT(amplitude, 0.001) << preset;
      }
    }
  }
}

// ---------------------------------------------------------------- balance at 100 Hz, both presets

class Balance100Hz : public ::testing::TestWithParam<std::string> {};

TEST_P(Balance100Hz, LqrOnTheCommandVoltageKeepsItUpFor10s) {
  // Table 3's torque gains cannot run at 10 ms on either preset (above). The same weights designed on
  // the actual input, the amplifier's reference voltage (`hilbench lqr` without --input), can: the
  // fast pole drops from hundreds of rad/s to ~10.
  const std::string preset = GetParam();
  const auto k = cli_gains(preset, {});
  ASSERT_EQ(k.size(), 4u);
  std::cout << "[seed001] " << preset << " volts LQR K = [" << k[0] << ", " << k[1] << ", " << k[2] << ", " << k[3]
            << "]\n";
  for (const Sensing sensing : {Sensing::state, Sensing::host}) {
    auto sim = make_sim(preset);
    const LoopRun run = run_state_feedback(*sim, k, {0.0, 0.0, 0.1, 0.0}, 0.01, 10.0, Channel::volts, sensing);
    const char* how = sensing == Sensing::state ? "true state" : "counts, differences, 1-period delay";
    std::cout << "[seed001] " << preset << " 100 Hz (" << how << "): max |alpha| " << run.max_abs_alpha
              << ", last-second max |alpha| " << run.max_abs_alpha_late << ", theta(10 s) " << run.final_theta
              << ", max |v| " << run.max_abs_u << "\n";
    EXPECT_FALSE(run.fell) << how;
    EXPECT_LT(run.max_abs_alpha, 0.11) << how;
    EXPECT_LT(run.max_abs_alpha_late, 0.02) << how;
    EXPECT_LT(run.max_abs_u, 10.0) << how << ": inside the +-10 V command range";
  }
  // Table 3's torque gains at 100 Hz fall (the report: 10 ms on hardware, 9 ms in Simulink).
  auto sim = make_sim(preset);
  EXPECT_TRUE(run_state_feedback(*sim, kReportK, {0.0, 0.0, 0.1, 0.0}, 0.01, 10.0, Channel::torque).fell);
}

INSTANTIATE_TEST_SUITE_P(Presets, Balance100Hz, ::testing::Values(kTable, kSimulink),
                         [](const auto& info) { return info.param == kTable ? std::string("Table2") : std::string("Simulink"); });

// ---------------------------------------------------------------- friction (§1.4, §2.3)

TEST(FurutaSeed001, ArmSticksUntilBreakAwayAndSticksAgain) {
  // Pendulum hanging at rest, a slow command ramp: held while Ka·Kt·v < T_f,θ, slipping beyond
  // (1.98e-3 / 0.0424 = 46.7 mV); at rest again, exactly, when the command is removed.
  for (const double ratio : {1.0, 1.5}) {
    auto sim = make_sim(kTable, {{"static_ratio", ratio}});
    sim->reset(0.0, std::vector<double>{0.0, 0.0, pi, 0.0});
    double break_v = NAN;
    for (int k = 1; k <= 2000 && std::isnan(break_v); ++k) {
      const double v = 1e-4 * k;  // 0.1 V/s in 1 ms steps
      sim->set_inputs(std::vector<double>{v});
      sim->advance_to(k * 1e-3);
      if (sim->mode()[0] != 0) break_v = v;
      else ASSERT_EQ(sim->state()[0], 0.0) << "stuck arm moved at " << v << " V";
    }
    expect_within(break_v, ratio * 1.98e-3 / 0.0424, 5e-3, "break-away command, static ratio " + std::to_string(ratio));
    EXPECT_EQ(sim->mode()[0], 1);
    sim->advance_to(sim->time() + 0.2);
    EXPECT_GT(sim->state()[1], 0.0) << "slipping forward";
    sim->set_inputs(std::vector<double>{0.0});
    sim->advance_to(sim->time() + 2.0);
    EXPECT_EQ(sim->mode()[0], 0) << "stuck again";
    EXPECT_EQ(sim->state()[1], 0.0);
    const double rest = sim->state()[0];
    EXPECT_GT(rest, 0.0);
    // Inside the band in reverse: still held; beyond it: slipping back.
    sim->set_inputs(std::vector<double>{-0.9 * ratio * 1.98e-3 / 0.0424});
    sim->advance_to(sim->time() + 0.5);
    EXPECT_EQ(sim->mode()[0], 0);
    EXPECT_EQ(sim->state()[0], rest);
    sim->set_inputs(std::vector<double>{-1.2 * ratio * 1.98e-3 / 0.0424});
    sim->advance_to(sim->time() + 0.3);
    EXPECT_LT(sim->state()[1], 0.0);
    EXPECT_LT(sim->state()[0], rest);
    EXPECT_GE(sim->event_count("arm_break_forward"), 1u);
    EXPECT_GE(sim->event_count("arm_break_reverse"), 1u);
    EXPECT_GE(sim->event_count("arm_stop"), 1u);
  }
}

struct Swing {
  std::vector<double> peak_t, peak_amplitude;  // maxima of α − π
  bool stuck_at_end = false;
  double rest = 0.0;
};

// Experiment 2 (§2.3): the arm clamped to the table, the pendulum released from π + a0; 1 ms samples.
Swing pendulum_swing(const std::string& preset, const Overrides& extra, double a0, double duration) {
  Overrides o = extra;
  o["arm_coulomb_nm"] = 10.0;  // a clamp, not friction: far beyond any coupling torque
  auto sim = make_sim(preset, o);
  sim->reset(0.0, std::vector<double>{0.0, 0.0, pi + a0, 0.0});
  Swing s;
  double prev2 = a0, prev1 = a0;
  for (int k = 1; k <= static_cast<int>(duration * 1000); ++k) {
    sim->advance_to(k * 1e-3);
    const double a = sim->state()[2] - pi;
    if (prev1 > prev2 && prev1 >= a && prev1 > 0.0 && k > 2) {
      s.peak_t.push_back((k - 1) * 1e-3);
      s.peak_amplitude.push_back(prev1);
    }
    prev2 = prev1;
    prev1 = a;
    EXPECT_EQ(sim->state()[0], 0.0);
  }
  s.stuck_at_end = sim->mode()[1] == 0;
  s.rest = prev1;
  return s;
}

TEST(FurutaSeed001, PendulumSwingPeriodWithTheArmClamped) {
  // [derived] 2π·sqrt(C3/C4): 0.740 s (Table 2), 0.943 s (code). The rig measured 0.81 s (between the two:
  // CAD under-, the code over-estimates the pendulum's inertia); neither preset is tuned to it.
  for (const auto& [preset, period] : {std::pair{kTable, 0.740}, std::pair{kSimulink, 0.943}}) {
    const Swing s = pendulum_swing(preset, {}, 0.1, 4.0);
    ASSERT_GE(s.peak_t.size(), 3u) << preset;
    const double measured = (s.peak_t.back() - s.peak_t.front()) / static_cast<double>(s.peak_t.size() - 1);
    expect_within(measured, period, 5e-3, preset + " swing period");
  }
}

TEST(FurutaSeed001, PendulumCoulombDecayMatchesTheIdentificationFormula) {
  // Appendix B: T_f = m g r · Δθ / 4 with Δθ the amplitude lost per cycle in the linear-decay region. With
  // the viscous term off, the model loses 4 T_f / C4 = 0.01752 rad per cycle, and the formula returns the
  // preset's T_f,α; at the end the pendulum sticks inside ±T_f/C4 (stiction).
  const double c4 = 0.08 * 9.81 * 0.08, tf = 2.75e-4;
  const Swing s = pendulum_swing(kTable, {{"pendulum_viscous", 0.0}}, 0.1, 6.0);
  ASSERT_GE(s.peak_amplitude.size(), 4u);
  std::vector<double> drops;
  for (std::size_t i = 1; i < s.peak_amplitude.size(); ++i) drops.push_back(s.peak_amplitude[i - 1] - s.peak_amplitude[i]);
  std::sort(drops.begin(), drops.end());
  const double median = drops[drops.size() / 2];
  expect_within(median, 4.0 * tf / c4, 0.01, "amplitude lost per cycle");
  expect_within(c4 * median / 4.0, tf, 0.01, "identified T_f,alpha");
  EXPECT_TRUE(s.stuck_at_end);
  EXPECT_LE(std::abs(s.rest), tf / c4 + 1e-9);
}

TEST(FurutaSeed001, FreeDropSettlesHangingWithTheArmAtRest) {
  // §5.1: released near upright with the motor unpowered, the pendulum falls, swings about ±π and comes
  // to rest there; the arm swings with it and is held by its friction at the end.
  auto sim = make_sim(kTable);
  sim->reset(0.0, std::vector<double>{0.0, 0.0, 0.05, 0.0});
  double theta_min = 0.0, theta_max = 0.0;
  for (int k = 1; k <= 600; ++k) {
    sim->advance_to(k * 0.1);
    theta_min = std::min(theta_min, sim->state()[0]);
    theta_max = std::max(theta_max, sim->state()[0]);
  }
  const double alpha = sim->state()[2];
  EXPECT_NEAR(std::abs(std::remainder(alpha, 2.0 * pi)), pi, 2.75e-4 / (0.08 * 9.81 * 0.08) + 1e-9) << alpha;
  EXPECT_EQ(sim->mode()[0], 0) << "arm stuck";
  EXPECT_EQ(sim->mode()[1], 0) << "pendulum stuck";
  EXPECT_GT(theta_max - theta_min, 0.05) << "the arm moved while the pendulum swung";
}

// ---------------------------------------------------------------- actuator, sensors, energy

TEST(FurutaSeed001, ActuatorChainAndEncoders) {
  auto sim = make_sim(kTable);
  sim->set_inputs(std::vector<double>{12.0});
  EXPECT_EQ(sim->inputs()[0], 10.0) << "+-10 V reference range";
  sim->set_inputs(std::vector<double>{std::nan("")});
  EXPECT_EQ(sim->inputs()[0], 0.0);
  sim->set_inputs(std::vector<double>{2.5});
  auto y = sim->outputs();
  EXPECT_DOUBLE_EQ(y[2], 2.5) << "1 A/V";
  EXPECT_DOUBLE_EQ(y[3], 2.5 * 0.0424);
  auto limited = make_sim(kTable, {{"driver_gain_a_per_v", 2.0}, {"current_limit_a", 3.0}});
  limited->set_inputs(std::vector<double>{-2.5});
  EXPECT_DOUBLE_EQ(limited->outputs()[2], -3.0) << "current limit";
  // 500 lines ×4 = 2000 counts per turn: 0.18° per count (§1.8).
  EXPECT_EQ(sim->model().parameters().get("theta_counts_per_turn"), 2000.0);
  EXPECT_EQ(sim->model().parameters().get("alpha_counts_per_turn"), 2000.0);
  const QuadratureEncoder alpha{2000, pi, 1};
  EXPECT_NEAR(alpha.resolution_rad() * 180.0 / pi, 0.18, 1e-12);
  EXPECT_EQ(alpha.count(pi), 0);
  EXPECT_EQ(alpha.count(1e-9), -1000) << "upright is half a turn from the hanging zero";
}

TEST(FurutaSeed001, EnergyZeroUprightAndConservedWithoutFriction) {
  // §1.5: E = 0 upright at rest, −2 m2 g l21 hanging (−0.12557 J Table 2, −0.12770 J code).
  for (const auto& [preset, hanging] : {std::pair{kTable, -0.125568}, std::pair{kSimulink, -0.127697}}) {
    auto sim = make_sim(preset, {{"arm_coulomb_nm", 0.0}, {"pendulum_coulomb_nm", 0.0}, {"pendulum_viscous", 0.0}});
    sim->reset(0.0, std::vector<double>{0.0, 0.0, pi, 0.0});
    EXPECT_NEAR(sim->mechanical_energy(), hanging, 2e-6) << preset;
    sim->reset(0.0, std::vector<double>{0.0, 2.0, 2.5, -3.0});
    const double e0 = sim->mechanical_energy();
    double worst = 0.0;
    for (int k = 1; k <= 300; ++k) {
      sim->advance_to(k * 0.01);
      worst = std::max(worst, std::abs(sim->mechanical_energy() - e0));
    }
    EXPECT_LT(worst, 1e-6) << preset << ": drift over 3 s, E0 = " << e0;
  }
}

TEST(FurutaSeed001, LinearizeCliUprightAndHanging) {
  const auto up = run_json({"linearize", "--plant", kTable, "--at", "upright"});
  EXPECT_EQ(up["states"], (nlohmann::json{"theta_rad", "theta_dot_rad_s", "alpha_rad", "alpha_dot_rad_s"}));
  EXPECT_EQ(up["inputs"], (nlohmann::json{"v_cmd"}));
  ASSERT_EQ(up["poles"].size(), 4u);
  EXPECT_NEAR(up["poles"][3]["re"].get<double>(), 11.496, 0.01);
  const auto down = run_json({"linearize", "--plant", kSimulink, "--at", "hanging"});
  ASSERT_EQ(down["poles"].size(), 4u);
  for (const auto& p : down["poles"]) EXPECT_LE(p["re"].get<double>(), 1e-9) << "hanging is stable";
}

// ---------------------------------------------------------------- serve over a pty

TEST(FurutaSeed001Serve, BootsAndAnswersOverAPty) {
  TempDir dir;
  ServeProcess server({"--plant", kTable, "--link", (dir / "furuta.tty").string(), "--boot-ms", "100", "--no-realtime"});
  EXPECT_NE(server.ready_line().find("furuta-seed001"), std::string::npos) << server.ready_line();
  SerialHost host(server.link(), 250000);
  EXPECT_EQ(host.read_line(5.0), "--- MCU starting ---\r\n");
  const auto boot = host.read(24, 5.0);
  ASSERT_EQ(boot.size(), 24u);
  std::int32_t theta_counts = 0, alpha_counts = 0;
  std::memcpy(&theta_counts, &boot[4], 4);
  std::memcpy(&alpha_counts, &boot[8], 4);
  EXPECT_EQ(theta_counts, 0);
  EXPECT_EQ(alpha_counts, 0);
  // 0.5 V = 21 mN m, ten times the arm's break-away: the arm counter runs forward.
  for (int i = 0; i < 60; ++i) {
    host.write_float(0.5f);
    const auto p = host.read(24, 5.0);
    ASSERT_EQ(p.size(), 24u) << i;
    float echo = 0;
    std::memcpy(&echo, &p[12], 4);
    EXPECT_EQ(echo, 0.5f);
    std::memcpy(&theta_counts, &p[4], 4);
  }
  EXPECT_GT(theta_counts, 0);
  EXPECT_EQ(server.stop(), 0);
  EXPECT_EQ(server.final_stats()["commands"], 60) << server.output();
}

}  // namespace
}  // namespace hilbench::test
