// furuta-seed004 ("report-numeric") and furuta-seed004-table against the numbers of docs/reference/seed_004.md:
// the printed A, B and poles (§1.8) through the real `hilbench linearize`/`lqr` CLI, Table 1's linear models
// (§1.9), the PWM chain with its ±40-count dead zone (§2.2, §4.2), the encoders (§2.2), the derived LQR and
// pole-placement numbers (§3.1, §3.2), LQR balance from 0.1 rad at 100 Hz, and `serve` over a real pty.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "control_math/continuous_lqr.hpp"
#include "furuta_fixture.hpp"
#include "plant/analysis/linearization.hpp"
#include "plant/analysis/operating_point_lookup.hpp"
#include "plant/models/furuta_encoder.hpp"
#include "plant/models/furuta_seed004_model.hpp"
#include "support/run_process.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr const char* kNumeric = "furuta-seed004";
constexpr const char* kTable = "furuta-seed004-table";

// The report's numeric model orders the state [θ, α, θ̇, α̇]; this model (like seed 000) [θ, θ̇, α, α̇].
// report_to_model[i] is the model's index of the report's state i.
constexpr int report_to_model[4] = {0, 2, 1, 3};

// §1.8 as printed, report state order, input V_m.
constexpr double kPrintedA[4][4] = {{0, 0, 1, 0}, {0, 0, 0, 1}, {0, 1.1858, -438.7442, 0}, {0, 9.0638, -71.4132, 0}};
constexpr double kPrintedB[4] = {0, 0, 0.5720, 0.0931};

std::unique_ptr<PlantSimulator> make_sim(const std::string& preset, const std::map<std::string, double>& overrides = {}) {
  PlantDefinition def = load_plant(preset);
  for (const auto& [name, value] : overrides) def.model->parameters().set(name, value);
  def.model->parameters_changed();
  return std::make_unique<PlantSimulator>(std::move(def.model), def.integrator);
}

LinearModel linearize_preset(const std::string& preset, const std::string& at = "upright",
                             const std::map<std::string, double>& overrides = {}) {
  PlantDefinition def = load_plant(preset);
  for (const auto& [name, value] : overrides) def.model->parameters().set(name, value);
  def.model->parameters_changed();
  const OperatingPoint point = find_operating_point(*def.model, at, "--at");
  EXPECT_LT(equilibrium_residual(*def.model, point), 1e-12);
  return linearize(*def.model, point, select_input_channels(*def.model, "", "--input"));
}

nlohmann::json run_json(const std::vector<std::string>& args) {
  const ProcessResult r = run_hilbench(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

void expect_within(double got, double want, double fraction, const std::string& what) {
  EXPECT_NEAR(got, want, std::abs(want) * fraction) << what << ": got " << got << ", want " << want;
}

Eigen::MatrixXd diag(std::initializer_list<double> d) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(d.size()));
  Eigen::Index i = 0;
  for (const double x : d) v(i++) = x;
  return v.asDiagonal();
}

// The closed-loop gains used below (model state order), designed with design_continuous_lqr on each preset's
// upright linearisation and checked against it in LqrGainsUsedForBalancing.
const std::vector<double> kTableK{-3.1623, -4.2977, 97.6689, 33.5156};            // Q = diag(10, 0, 100, 0), R = 1
const std::vector<double> kNumericK{-1.0, -1534.77, 28276.7, 9493.30};          // Q = diag(1, 0, 1, 0), R = 1

// ---------------------------------------------------------------------------------------------------------
// "report-numeric": the printed linear model

TEST(FurutaSeed004Numeric, LinearizeCliReproducesThePrintedAAndB) {
  const auto j = run_json({"linearize", "--plant", kNumeric, "--at", "upright"});
  EXPECT_EQ(j["states"], (nlohmann::json{"theta_rad", "theta_dot_rad_s", "alpha_rad", "alpha_dot_rad_s"}));
  EXPECT_EQ(j["inputs"], (nlohmann::json{"v_cmd"}));
  EXPECT_EQ(j["equilibrium_residual"].get<double>(), 0.0);
  for (int r = 0; r < 4; ++r) {
    const auto mr = static_cast<std::size_t>(report_to_model[r]);
    for (int c = 0; c < 4; ++c) {
      const auto mc = static_cast<std::size_t>(report_to_model[c]);
      const double got = j["A"][mr][mc], want = kPrintedA[r][c];
      if (want == 0.0) EXPECT_NEAR(got, 0.0, 1e-9) << "A(" << r << "," << c << ") in the report's order";
      else expect_within(got, want, 0.01, "A(" + std::to_string(r) + "," + std::to_string(c) + ")");
      if (want != 0.0) expect_within(got, want, 2e-5, "A tight");  // the fit leaves < 1.1e-5
    }
    const double got = j["B"][mr][0], want = kPrintedB[r];
    if (want == 0.0) EXPECT_NEAR(got, 0.0, 1e-9) << "B(" << r << ")";
    else expect_within(got, want, 2e-5, "B(" + std::to_string(r) + ")");
  }
  // y = [θ, α] = C x (the report's corrected C = [1 0 0 0; 0 1 0 0] in its order), D = 0.
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(j["C"][static_cast<std::size_t>(r)][static_cast<std::size_t>(report_to_model[c])].get<double>(),
                  r == c ? 1.0 : 0.0, 1e-9);
    }
    EXPECT_NEAR(j["D"][static_cast<std::size_t>(r)][0].get<double>(), 0.0, 1e-12);
  }
}

TEST(FurutaSeed004Numeric, OpenLoopPolesAreTheReports) {
  const auto j = run_json({"linearize", "--plant", kNumeric});
  const double report[] = {-438.7447, -2.9782, 0.0, 2.9786};  // §1.8, sorted
  ASSERT_EQ(j["poles"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(j["poles"][i]["im"].get<double>(), 0.0, 1e-9);
    const double re = j["poles"][i]["re"];
    if (report[i] == 0.0) EXPECT_NEAR(re, 0.0, 1e-9);
    else expect_within(re, report[i], 1e-4, "pole " + std::to_string(i));
  }
}

TEST(FurutaSeed004Numeric, PresetCarriesTheFittedMotorAndInertias) {
  const PlantDefinition def = load_plant(kNumeric);
  const auto& model = dynamic_cast<const FurutaSeed004Model&>(*def.model);
  // §1.9: G1 = 4.159e-3 N m per input unit, b_a + G2 = 3.190 N m s/rad, J_a = J_p = 0.005486.
  expect_within(model.motor().g1(), 4.1592e-3, 1e-4, "G1");
  expect_within(model.motor().g2() + def.model->parameters().get("arm_viscous"), 3.1903, 1e-4, "b_a + G2");
  expect_within(def.model->parameters().get("arm_inertia_kg_m2"), 0.0054855, 1e-4, "j_a");
  expect_within(def.model->parameters().get("pendulum_inertia_kg_m2"), 0.0054857, 1e-4, "j_p");
}

TEST(FurutaSeed004Numeric, LqrCliMatchesTheDerivedGains) {
  // §3.2's illustrative gains (derived by the reference on the printed A, B; the report prints none).
  // Report order Q = diag(1, 1, 0, 0) is diag(1, 0, 1, 0) here, and K comes back in this model's order.
  // The design is badly conditioned (two poles at ±2.978 nearly cancel), so the printed matrices'
  // 5 digits move K by ~0.5 %: 1 % is the tolerance.
  struct Case {
    const char* q;
    const char* r;
    double k_report_order[4];
  };
  const Case cases[] = {{"1,0,1,0", "1", {-1.0, 28406.6, -1541.8, 9536.9}},
                        {"1,0,1,0", "1e-5", {-316.2, 32326.0, -1755.2, 10852.3}},
                        {"10,0,1,0", "1e-6", {-3162.3, 67705.6, -3681.8, 22729.1}}};
  for (const Case& c : cases) {
    const auto j = run_json({"lqr", "--plant", kNumeric, "--Q", c.q, "--R", c.r, "--at", "upright"});
    ASSERT_EQ(j["K"][0].size(), 4u);
    for (int i = 0; i < 4; ++i) {
      expect_within(j["K"][0][static_cast<std::size_t>(report_to_model[i])].get<double>(), c.k_report_order[i], 0.01,
                    std::string("Q ") + c.q + " R " + c.r + " K" + std::to_string(i));
    }
    for (const auto& p : j["closed_loop_poles"]) EXPECT_LT(p["re"].get<double>(), 0.0);
    EXPECT_LT(j["relative_residual"].get<double>(), 1e-8);
  }
  // Q = diag(1,1,0,0), R = 1: closed-loop poles −438.74, −2.979, −2.978, −0.0013.
  const auto j = run_json({"lqr", "--plant", kNumeric, "--Q", "1,0,1,0", "--R", "1"});
  expect_within(j["closed_loop_poles"][0]["re"].get<double>(), -438.74, 1e-4, "fast pole");
  expect_within(j["closed_loop_poles"][1]["re"].get<double>(), -2.979, 1e-3, "pair");
  expect_within(j["closed_loop_poles"][2]["re"].get<double>(), -2.978, 1e-3, "pair");
  expect_within(j["closed_loop_poles"][3]["re"].get<double>(), -0.0013, 0.01, "slow pole");
}

TEST(FurutaSeed004Numeric, PolePlacementGainGivesTheReportsClosedLoopPoles) {
  // §3.1: the report places −43.4715, −28.9810, −2 ± 2.0974j (t_s 2 s, 5 % overshoot, −10/−15 ω_n); its
  // gain (derived by the reference with place_poles on the printed A, B) is K_pp = [−2085.39, 29749.91,
  // −1887.54, 7705.52] in its order. Pole placement amplifies the printed 5 digits: within 2.5 %.
  const LinearModel lin = linearize_preset(kNumeric);
  const double kpp_report[4] = {-2085.39, 29749.91, -1887.54, 7705.52};
  Eigen::RowVector4d k;
  for (int i = 0; i < 4; ++i) k(report_to_model[i]) = kpp_report[i];
  const auto poles = sorted_eigenvalues(lin.A - lin.B * k);
  expect_within(poles[0].real(), -43.4715, 0.025, "fast");
  expect_within(poles[1].real(), -28.9810, 0.025, "second");
  expect_within(poles[2].real(), -2.0, 0.025, "pair re");
  expect_within(std::abs(poles[2].imag()), 2.0974, 0.025, "pair im");
}

// ---------------------------------------------------------------------------------------------------------
// "table": Table 1

TEST(FurutaSeed004Table, OutputShaftMotorLinearModel) {
  // §1.9 "if K_t and K_m are already output-shaft values": A33 −9.364, A43 −1.441, B = 10.375, 1.596;
  // poles 0, −9.384, −2.883, +2.903.
  const LinearModel lin = linearize_preset(kTable);
  expect_within(lin.A(1, 1), -9.364, 1e-3, "A33");
  expect_within(lin.A(3, 1), -1.441, 1e-3, "A43");
  expect_within(lin.B(1, 0), 10.375, 1e-3, "B3");
  expect_within(lin.B(3, 0), 1.596, 1e-3, "B4");
  const auto poles = sorted_eigenvalues(lin.A);
  const double want[] = {-9.384, -2.883, 0.0, 2.903};
  for (std::size_t i = 0; i < 4; ++i) {
    if (want[i] == 0.0) EXPECT_NEAR(poles[i].real(), 0.0, 1e-9);
    else expect_within(poles[i].real(), want[i], 1e-3, "pole " + std::to_string(i));
  }
}

TEST(FurutaSeed004Table, PrintedMotorFormulaLinearModel) {
  // §1.9 "as printed (with k_g = 26)": A32 1.1041, A33 −2306.36, A42 8.5545, A43 −354.83, B = 269.75, 41.50;
  // poles 0, −2306.4, ±2.896.
  const LinearModel lin = linearize_preset(kTable, "upright", {{"constants_at_output_shaft", 0.0}});
  expect_within(lin.A(1, 2), 1.1041, 1e-3, "A32");
  expect_within(lin.A(1, 1), -2306.36, 1e-4, "A33");
  expect_within(lin.A(3, 2), 8.5545, 1e-3, "A42");
  expect_within(lin.A(3, 1), -354.83, 1e-4, "A43");
  expect_within(lin.B(1, 0), 269.75, 1e-4, "B3");
  expect_within(lin.B(3, 0), 41.50, 1e-3, "B4");
  const auto poles = sorted_eigenvalues(lin.A);
  expect_within(poles[0].real(), -2306.4, 1e-4, "motor pole");
  expect_within(poles[1].real(), -2.896, 1e-3, "stable pendulum pole");
  expect_within(poles[3].real(), 2.896, 1e-3, "unstable pendulum pole");
}

TEST(FurutaSeed004Table, HangingIsAStableSwing) {
  const auto j = run_json({"linearize", "--plant", kTable, "--at", "hanging"});
  for (const auto& p : j["poles"]) EXPECT_LT(p["re"].get<double>(), 1e-9);
  EXPECT_GT(std::abs(j["poles"][1]["im"].get<double>()), 2.0) << "the pendulum swings (about 2.9 rad/s)";
}

TEST(FurutaSeed004Table, FullScaleCommandSpinsTheArmAt127Rpm) {
  // §1.9: 1.108 rad/s per volt, ~127 RPM at 12 V. A little pendulum damping lets its swing settle; the
  // steady arm speed does not depend on it (steady torque balance G1·V = (b_a + G2)·θ̇).
  auto sim = make_sim(kTable, {{"pendulum_viscous", 0.02}});
  sim->reset(0.0, std::vector<double>{0.0, 0.0, std::numbers::pi, 0.0});
  sim->set_inputs(std::vector<double>{12.0});
  EXPECT_EQ(sim->outputs()[2], 255.0) << "full-scale duty";
  sim->advance_to(12.0);
  const double speed = sim->state()[1];
  expect_within(speed, 12.0 * 1.108, 2e-3, "arm speed at 12 V");
  EXPECT_NEAR(speed * 60.0 / (2.0 * std::numbers::pi), 127.0, 0.5) << "RPM";
}

// ---------------------------------------------------------------------------------------------------------
// The actuator chain and sensors (both presets share them)

TEST(FurutaSeed004Chain, VoltsToPwmCountsDirectionAndBack) {
  auto sim = make_sim(kTable);
  const auto apply = [&](double v) {
    sim->set_inputs(std::vector<double>{v});
    return sim->outputs();  // theta, alpha, pwm_counts, direction, motor_voltage_v, motor_torque_nm
  };
  auto y = apply(6.0);  // 127.5 counts, rounded to 128
  EXPECT_EQ(y[2], 128.0);
  EXPECT_EQ(y[3], 1.0);
  EXPECT_DOUBLE_EQ(y[4], 128.0 / 255.0 * 12.0);
  y = apply(-5.0);  // −106.25 → 106 counts reverse
  EXPECT_EQ(y[2], 106.0);
  EXPECT_EQ(y[3], -1.0);
  EXPECT_DOUBLE_EQ(y[4], -106.0 / 255.0 * 12.0);
  y = apply(30.0);
  EXPECT_EQ(y[2], 255.0) << "saturated at the 12 V supply";
  EXPECT_DOUBLE_EQ(y[4], 12.0);
  y = apply(-1e9);
  EXPECT_DOUBLE_EQ(y[4], -12.0);
  y = apply(std::nan(""));
  EXPECT_EQ(y[2], 0.0);
  EXPECT_EQ(y[4], 0.0);
  y = apply(INFINITY);
  EXPECT_EQ(y[4], 0.0) << "a non-finite command drives nothing";
}

TEST(FurutaSeed004Chain, DeadZoneOfFortyCounts) {
  // §2.2/§4.2: PWM in (−40, 40) gives no actuation. 40 counts of 255 at 12 V = 1.882 V.
  for (const char* preset : {kTable, kNumeric}) {
    auto sim = make_sim(preset);
    const double g1 = dynamic_cast<const FurutaSeed004Model&>(sim->model()).motor().g1();
    const auto torque_at = [&](double v) {
      sim->set_inputs(std::vector<double>{v});
      return sim->outputs();
    };
    for (const double v : {1.85, -1.85, 0.5, 39.49 / 255.0 * 12.0}) {  // 39 counts after rounding
      const auto y = torque_at(v);
      EXPECT_EQ(y[2], 0.0) << preset << " " << v << " V";
      EXPECT_EQ(y[3], 0.0);
      EXPECT_EQ(y[5], 0.0) << "no torque inside the dead zone (at rest)";
    }
    for (const double v : {1.90, -1.90, 39.51 / 255.0 * 12.0}) {  // 40 counts
      const auto y = torque_at(v);
      EXPECT_EQ(y[2], 40.0) << preset << " " << v << " V";
      EXPECT_NEAR(y[5], std::copysign(g1 * 40.0 / 255.0 * 12.0, v), 1e-15) << "full duty applied just outside";
    }
  }
  // In motion: from hanging at rest, 1.85 V held for a second leaves the arm exactly where it was;
  // 1.90 V turns it (steady 1.108 rad/s per applied volt).
  auto sim = make_sim(kTable);
  sim->reset(0.0, std::vector<double>{0.0, 0.0, std::numbers::pi, 0.0});
  sim->set_inputs(std::vector<double>{1.85});
  sim->advance_to(1.0);
  EXPECT_LT(std::abs(sim->state()[0]), 1e-12) << "inside the dead zone the arm does not move";
  EXPECT_LT(std::abs(sim->state()[1]), 1e-12);
  sim->set_inputs(std::vector<double>{1.90});
  sim->advance_to(2.0);
  EXPECT_GT(sim->state()[0], 0.5);
  EXPECT_GT(sim->state()[1], 1.5);
}

TEST(FurutaSeed004Chain, LinearisationSeesTheIdealActuator) {
  // The chain is applied to each held command, not inside the right-hand side, so linearising about
  // v = 0 (inside the dead zone) still gives the report's B, as its linear model (Scenario 1) has.
  const LinearModel lin = linearize_preset(kNumeric, "upright", {{"pwm_dead_zone_counts", 40.0}});
  EXPECT_GT(lin.B(1, 0), 0.5);
}

TEST(FurutaSeed004Sensors, EncodersCountAsTheDecodersReport) {
  const PlantDefinition def = load_plant(kTable);
  // 600 PPR pendulum encoder, x4: 2400 counts/turn, 2.618 mrad (0.15°); zeroed hanging at boot.
  const QuadratureEncoder alpha{def.model->parameters().get("alpha_counts_per_turn"), std::numbers::pi, 1};
  EXPECT_EQ(alpha.counts_per_turn, 2400.0);
  EXPECT_NEAR(alpha.resolution_rad(), 2.618e-3, 1e-6);
  EXPECT_EQ(alpha.count(std::numbers::pi), 0);
  EXPECT_EQ(alpha.count(1e-9), -1200) << "upright is half a turn from the boot zero";
  // Arm: the gear motor's encoder (assumed 11 PPR x4 on the motor shaft, x26 gear).
  const QuadratureEncoder theta{def.model->parameters().get("theta_counts_per_turn"), 0.0, 1};
  EXPECT_EQ(theta.counts_per_turn, 11.0 * 4.0 * 26.0);
  EXPECT_EQ(theta.count(2.0 * std::numbers::pi + 1e-9), 1144);
}

TEST(FurutaSeed004Model, FrictionlessSwingConservesTheReportsEnergy) {
  // With no damping and no back-EMF (a free motor), E = ½q̇ᵀMq̇ + m_p g l_p (cos α − 1) is conserved;
  // hanging at rest E = −2 m_p g l_p (§1.10, the swing-up's energy).
  auto sim = make_sim(kTable, {{"arm_viscous", 0.0}, {"back_emf_v_s_per_rad", 0.0}});
  sim->reset(0.0, std::vector<double>{0.0, 2.0, 2.5, -3.0});
  const double e0 = sim->mechanical_energy();
  double worst = 0.0;
  for (int k = 1; k <= 300; ++k) {
    sim->advance_to(k * 0.01);
    worst = std::max(worst, std::abs(sim->mechanical_energy() - e0));
  }
  EXPECT_LT(worst, 1e-6 * std::max(1.0, std::abs(e0))) << "E0 = " << e0;
  sim->reset(0.0, std::vector<double>{0.0, 0.0, std::numbers::pi, 0.0});
  EXPECT_NEAR(sim->mechanical_energy(), -2.0 * 0.06 * 9.81 * 0.09, 1e-12);
}

// ---------------------------------------------------------------------------------------------------------
// LQR balance from α = 0.1 rad, 100 Hz zero-order hold, the full chain (±12 V, quantised PWM, dead zone)

TEST(FurutaSeed004Balance, LqrGainsUsedForBalancing) {
  const controllers::ContinuousLqrDesign table = controllers::design_continuous_lqr(linearize_preset(kTable).A, linearize_preset(kTable).B, diag({10, 0, 100, 0}),
                                     Eigen::MatrixXd::Constant(1, 1, 1.0));
  const LinearModel numeric_lin = linearize_preset(kNumeric);
  const controllers::ContinuousLqrDesign numeric = controllers::design_continuous_lqr(numeric_lin.A, numeric_lin.B, diag({1, 0, 1, 0}), Eigen::MatrixXd::Constant(1, 1, 1.0));
  for (int i = 0; i < 4; ++i) {
    expect_within(table.K(0, i), kTableK[static_cast<std::size_t>(i)], 1e-4, "table K" + std::to_string(i));
    expect_within(numeric.K(0, i), kNumericK[static_cast<std::size_t>(i)], 1e-4, "numeric K" + std::to_string(i));
  }
}

TEST(FurutaSeed004Balance, TablePresetBalancesForTenSeconds) {
  auto sim = make_sim(kTable);
  const ClosedLoopRun run = run_state_feedback(*sim, kTableK, {0.0, 0.0, 0.1, 0.0}, 0.01, 10.0);
  ASSERT_EQ(run.t.size(), 1001u);
  double worst_alpha_after_3s = 0.0, worst_theta = 0.0, worst_v = 0.0;
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    if (run.t[i] >= 3.0) worst_alpha_after_3s = std::max(worst_alpha_after_3s, std::abs(run.alpha[i]));
    worst_theta = std::max(worst_theta, std::abs(run.theta[i]));
    worst_v = std::max(worst_v, std::abs(run.v[i]));
  }
  std::cout << "[seed004 table] true state: max |alpha| after 3 s " << worst_alpha_after_3s << " rad, alpha(10 s) "
            << run.alpha.back() << ", max |theta| " << worst_theta << " rad, max |v| " << worst_v << " V\n";
  // Inside ±40 counts (1.88 V) nothing drives the arm: with the α gain of 97.7 V/rad the pendulum may lean
  // about 1.88/97.7 = 0.019 rad before the bridge acts, so the dead zone leaves a limit cycle of that size.
  EXPECT_LT(worst_alpha_after_3s, 0.03) << "upright (within the dead zone's band) after 3 s";
  EXPECT_LT(worst_theta, 2.0) << "the arm stays near its start";
  EXPECT_LT(worst_v, 12.0) << "the catch needs about 9.8 V, within the supply";
  // Without the dead zone (the report's Scenario 1, ideal motor) the same gains settle it.
  auto ideal = make_sim(kTable, {{"pwm_dead_zone_counts", 0.0}});
  const ClosedLoopRun settled = run_state_feedback(*ideal, kTableK, {0.0, 0.0, 0.1, 0.0}, 0.01, 10.0);
  double ideal_worst = 0.0;
  for (std::size_t i = 300; i < settled.t.size(); ++i) ideal_worst = std::max(ideal_worst, std::abs(settled.alpha[i]));
  std::cout << "[seed004 table] no dead zone: max |alpha| after 3 s " << ideal_worst << " rad, theta(10 s) "
            << settled.theta.back() << " rad\n";
  EXPECT_LT(ideal_worst, 0.005);
  EXPECT_LT(std::abs(settled.theta.back()), 0.05);
}

TEST(FurutaSeed004Balance, TablePresetBalancesOnEncoderCountsToo) {
  // As a host over the wire sees it: angles from the counters (2400 and 1144 per turn, pendulum zeroed
  // hanging), velocities by backward difference over the 10 ms period.
  auto sim = make_sim(kTable);
  sim->reset(0.0, std::vector<double>{0.0, 0.0, 0.1, 0.0});
  const QuadratureEncoder theta_enc{1144, 0.0, 1}, alpha_enc{2400, std::numbers::pi, 1};
  const auto measure = [&] {
    const auto x = sim->state();
    return std::pair{theta_enc.count(x[0]) * theta_enc.resolution_rad(),
                     alpha_enc.count(x[2]) * alpha_enc.resolution_rad() + std::numbers::pi};
  };
  auto previous = measure();
  double worst_alpha_after_3s = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const auto now = measure();
    const double xe[4] = {now.first, (now.first - previous.first) / 0.01, now.second, (now.second - previous.second) / 0.01};
    previous = now;
    double u = 0.0;
    for (int i = 0; i < 4; ++i) u -= kTableK[static_cast<std::size_t>(i)] * xe[i];
    sim->set_inputs(std::vector<double>{u});
    sim->advance_to((k + 1) * 0.01);
    if (sim->time() >= 3.0) worst_alpha_after_3s = std::max(worst_alpha_after_3s, std::abs(sim->state()[2]));
    ASSERT_LT(std::abs(sim->state()[2]), 0.5) << "fell at " << sim->time() << " s";
  }
  std::cout << "[seed004 table] encoder counts: max |alpha| after 3 s " << worst_alpha_after_3s << " rad, theta(10 s) "
            << sim->state()[0] << " rad\n";
  EXPECT_LT(worst_alpha_after_3s, 0.03);
  EXPECT_LT(std::abs(sim->state()[0]), 2.0);
}

TEST(FurutaSeed004Balance, NumericPresetCannotCatchTenthOfARadianOnTwelveVolts) {
  // The printed model's motor turns the arm at −B3/A33 = 1.30 mrad/s per volt: at ±12 V the arm speed
  // can change by at most 2·0.0156 rad/s, which moves the pendulum's unstable mode (α̇ + ω α) by at most
  // (A43/A33)·v_max. From rest that catches only |α0| < (A43/A33)·v_max/ω ≈ 0.85 mrad — less than one
  // count of the 2400-count encoder. So from 0.1 rad the pendulum falls whatever the gains.
  const LinearModel lin = linearize_preset(kNumeric);
  const double v_max = -lin.B(1, 0) / lin.A(1, 1) * 12.0;
  const double coupling = lin.A(3, 1) / lin.A(1, 1);
  const double omega = sorted_eigenvalues(lin.A)[3].real();
  const double catchable = coupling * v_max / omega;
  EXPECT_NEAR(catchable, 8.55e-4, 1e-5);
  auto sim = make_sim(kNumeric);
  const ClosedLoopRun run = run_state_feedback(*sim, kNumericK, {0.0, 0.0, 0.1, 0.0}, 0.01, 3.0);
  EXPECT_GT(std::abs(run.alpha.back()), 1.0) << "fallen within 3 s";
}

TEST(FurutaSeed004Balance, NumericPresetBalancesWithTheAuthorityItsGainsAsk) {
  // The same gains on the same nonlinear model do balance from 0.1 rad for 10 s once the bridge can
  // deliver what they ask (peak 2828 V): the printed model is consistent, only its actuator is too weak.
  // With the dead zone kept (40 counts of 4000 V) it still holds, with a small limit cycle.
  for (const double dead_zone : {0.0, 40.0}) {
    auto sim = make_sim(kNumeric, {{"supply_voltage_v", 4000.0}, {"pwm_dead_zone_counts", dead_zone}});
    const ClosedLoopRun run = run_state_feedback(*sim, kNumericK, {0.0, 0.0, 0.1, 0.0}, 0.01, 10.0);
    double worst_after_3s = 0.0, peak_v = 0.0;
    for (std::size_t i = 0; i < run.t.size(); ++i) {
      if (run.t[i] >= 3.0) worst_after_3s = std::max(worst_after_3s, std::abs(run.alpha[i]));
      peak_v = std::max(peak_v, std::abs(run.v[i]));
    }
    std::cout << "[seed004 numeric] 4000 V bridge, dead zone " << dead_zone << " counts: max |alpha| after 3 s "
              << worst_after_3s << " rad, peak command " << peak_v << " V\n";
    EXPECT_LT(worst_after_3s, 0.005) << "dead zone " << dead_zone;
    EXPECT_NEAR(peak_v, 2827.7, 1.0);
  }
}

// ---------------------------------------------------------------------------------------------------------
// serve over a real pty

struct FurutaPacket {
  std::uint32_t time = 0, control_bits = 0, control_time = 0, dt = 0;
  std::int32_t theta_counts = 0, alpha_counts = 0;
  static FurutaPacket decode(const std::vector<std::uint8_t>& b) {
    FurutaPacket p;
    EXPECT_EQ(b.size(), 24u);
    if (b.size() != 24) return p;
    std::memcpy(&p.time, &b[0], 4);
    std::memcpy(&p.theta_counts, &b[4], 4);
    std::memcpy(&p.alpha_counts, &b[8], 4);
    std::memcpy(&p.control_bits, &b[12], 4);
    std::memcpy(&p.control_time, &b[16], 4);
    std::memcpy(&p.dt, &b[20], 4);
    return p;
  }
};

std::uint32_t bits_of(float f) {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, 4);
  return b;
}

TEST(FurutaSeed004Serve, BothPresetsBootAndAnswerOverAPty) {
  for (const char* preset : {kNumeric, kTable}) {
    TempDir dir;
    ServeProcess server({"--plant", preset, "--link", (dir / "furuta.tty").string(), "--boot-ms", "100",
                         "--no-realtime", "--clock", "lockstep", "--ts", "0.01"});
    EXPECT_NE(server.ready_line().find(std::string("(") + preset + ", 250000 baud)"), std::string::npos) << server.ready_line();
    SerialHost host(server.link(), 250000);
    EXPECT_EQ(host.read_line(5.0), "--- MCU starting ---\r\n");
    const FurutaPacket boot = FurutaPacket::decode(host.read(24, 5.0));
    EXPECT_EQ(boot.theta_counts, 0);
    EXPECT_EQ(boot.alpha_counts, 0) << "zeroed hanging";
    // Inside the dead zone (1.5 V = 32 counts) for half a second: the arm does not move.
    FurutaPacket p;
    for (int k = 0; k < 50; ++k) {
      host.write_float(1.5f);
      p = FurutaPacket::decode(host.read(24, 5.0));
      ASSERT_EQ(p.control_bits, bits_of(1.5f)) << preset;
    }
    EXPECT_EQ(p.theta_counts, 0) << preset;
    EXPECT_EQ(p.alpha_counts, 0) << preset;
    // Full scale for half a second: the table rig spins (~13 rad/s, hundreds of counts); the
    // report-numeric motor creeps (0.0156 rad/s: about a count).
    for (int k = 0; k < 50; ++k) {
      host.write_float(12.0f);
      p = FurutaPacket::decode(host.read(24, 5.0));
      ASSERT_EQ(p.control_bits, bits_of(12.0f));
    }
    if (std::string(preset) == kTable) {
      EXPECT_GT(p.theta_counts, 500) << "table: " << p.theta_counts;
      EXPECT_NE(p.alpha_counts, 0) << "the arm's acceleration swings the pendulum";
    } else {
      EXPECT_GE(p.theta_counts, 0);
      EXPECT_LE(p.theta_counts, 3) << "report-numeric: " << p.theta_counts;
    }
    EXPECT_EQ(server.stop(), 0);
    EXPECT_EQ(server.final_stats()["commands"], 100);
  }
}

}  // namespace
}  // namespace hilbench::test
