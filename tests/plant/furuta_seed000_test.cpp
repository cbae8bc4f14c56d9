// furuta-seed000 against the numbers of its report (docs/reference/seed_000.md §3.2, §4.1, §5.2–5.3, §10).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control_math/continuous_lqr.hpp"
#include "core/config_error.hpp"
#include "furuta_fixture.hpp"
#include "plant/analysis/linearization.hpp"
#include "plant/analysis/operating_point_lookup.hpp"
#include "plant/models/furuta_encoder.hpp"

namespace hilbench::test {
namespace {

LinearModel linearize_furuta(const std::string& at, const std::string& input = "") {
  const PlantDefinition def = load_plant("furuta-seed000");
  const OperatingPoint point = find_operating_point(*def.model, at, "--at");
  EXPECT_LT(equilibrium_residual(*def.model, point), 1e-12);
  return linearize(*def.model, point, select_input_channels(*def.model, input, "--input"));
}

void expect_within(double got, double want, double fraction, const std::string& what) {
  EXPECT_NEAR(got, want, std::abs(want) * fraction) << what << ": got " << got << ", report " << want;
}

TEST(FurutaSeed000, OpenLoopPolesUprightMatchReport) {
  const auto poles = sorted_eigenvalues(linearize_furuta("upright").A);
  ASSERT_EQ(poles.size(), 4u);
  const double report[] = {-10.3814, -0.0177, 0.0, 10.3623};  // Table 4
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(poles[i].imag(), 0.0, 1e-9);
    if (report[i] == 0.0) {
      EXPECT_NEAR(poles[i].real(), 0.0, 1e-9);
    } else {
      expect_within(poles[i].real(), report[i], 0.005, "pole " + std::to_string(i));
    }
  }
}

TEST(FurutaSeed000, TorqueInputMatricesMatchReport) {
  const LinearModel lin = linearize_furuta("upright", "arm_torque_nm");
  // §3.2: the report's A (θ damping averaged over both directions) and B in rad/s² per N m.
  const double a[4][4] = {{0, 1, 0, 0},
                          {0, -2.665503e-2, -4.734499e+1, 4.464337e-3},
                          {0, 0, 0, 1},
                          {0, 2.041631e-2, 1.075753e+2, -1.014368e-2}};
  const double b[4] = {0, 896.696767, 0, -686.821092};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(lin.A(r, c), a[r][c], 1e-6 * std::max(1.0, std::abs(a[r][c]))) << r << c;
    EXPECT_NEAR(lin.B(r, 0), b[r], 1e-6 * std::max(1.0, std::abs(b[r]))) << r;
  }
  // The command-voltage input is the same column scaled by Ka·Kt.
  const LinearModel volts = linearize_furuta("upright");
  EXPECT_NEAR(volts.B(1, 0), 896.696767 * 0.0314499, 1e-5);
  EXPECT_NEAR(volts.D(2, 0), 1.0, 1e-9);  // motor current per volt: the 1 A/V driver
}

TEST(FurutaSeed000, LqrGainsMatchReport) {
  const LinearModel lin = linearize_furuta("upright", "arm_torque_nm");
  Eigen::MatrixXd q = Eigen::Vector4d(10, 40, 120, 60).asDiagonal();
  const controllers::ContinuousLqrDesign design = controllers::design_continuous_lqr(lin.A, lin.B, q, Eigen::MatrixXd::Constant(1, 1, 6.0));
  for (int i = 0; i < 4; ++i) expect_within(design.K(0, i), kReportK[static_cast<std::size_t>(i)], 0.005, "K" + std::to_string(i + 1));
  EXPECT_LT(design.care.relative_residual, 1e-10);
  // §4.1 [computed]: closed-loop poles in torque units −3174.6, −6.721 ± 2.614j, −0.5000.
  ASSERT_EQ(design.closed_loop_poles.size(), 4u);
  expect_within(design.closed_loop_poles[0].real(), -3174.6, 1e-3, "fast pole");
  expect_within(design.closed_loop_poles[1].real(), -6.721, 1e-3, "pair");
  expect_within(std::abs(design.closed_loop_poles[1].imag()), 2.614, 1e-3, "pair");
  expect_within(design.closed_loop_poles[3].real(), -0.5000, 1e-3, "slow pole");
}

TEST(FurutaSeed000, HangingLinearisationIsTheCorrectedOne) {
  // §1.10 [computed]: 0, −0.01767, −0.00957 ± 10.3718j (the appendix's own down model has sign bugs).
  const auto poles = sorted_eigenvalues(linearize_furuta("hanging").A);
  ASSERT_EQ(poles.size(), 4u);
  expect_within(poles[0].real(), -0.01767, 2e-3, "arm pole");
  expect_within(poles[1].real(), -0.00957, 5e-3, "swing decay");
  expect_within(std::abs(poles[1].imag()), 10.3718, 1e-4, "swing frequency");
  EXPECT_NEAR(poles[3].real(), 0.0, 1e-9);
}

TEST(FurutaSeed000, UnknownOperatingPointNamesTheKnownOnes) {
  const PlantDefinition def = load_plant("furuta-seed000");
  try {
    (void)find_operating_point(*def.model, "sideways", "--at");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--at: model furuta-seed000 has no operating point 'sideways' (known: upright, hanging)");
  }
}

TEST(FurutaSeed000, ReportLqrInVoltsSticksTheArmWithFriction) {
  // §5.2/§5.3: from α0 = 0.1 rad, the torque-designed gains applied as volts at 100 Hz; friction on.
  auto sim = make_furuta();
  const ClosedLoopRun run = run_state_feedback(*sim, kReportK, {0.0, 0.0, 0.1, 0.0}, 0.01, 15.0);
  ASSERT_EQ(run.t.size(), 1501u);
  ASSERT_NEAR(run.t[1000], 10.0, 1e-9);
  const double theta_10 = run.theta[1000];
  EXPECT_NEAR(theta_10, 0.545, 0.02) << "θ(10 s)";  // the reference's own reproduction: 0.5456
  EXPECT_LT(std::abs(run.alpha[1000]), 2e-4) << "balanced (within the pendulum's Coulomb band)";
  // Held at the forward Coulomb level: the command settles where Kt·v = Tctf (0.7135 V) and the arm only
  // creeps onto that boundary (as in the reference's reproduction: "creep saturates at Tctf"), θ̇
  // decaying without ever crossing zero: it cannot return.
  EXPECT_NEAR(run.v[1000], 0.0224389 / 0.0314499, 1e-3);
  EXPECT_LT(theta_10 - run.theta[900], 2e-3) << "creep over the tenth second";
  EXPECT_LT(run.theta.back() - theta_10, 5e-3) << "creep over the next five seconds";
  EXPECT_GE(run.theta.back(), theta_10);
  EXPECT_EQ(sim->event_count("arm_stop"), 0u) << "the arm never reversed";
}

TEST(FurutaSeed000, ReportLqrWithoutFrictionReturnsTheArmToZero) {
  auto sim = make_furuta(kNoCoulomb);
  const ClosedLoopRun run = run_state_feedback(*sim, kReportK, {0.0, 0.0, 0.1, 0.0}, 0.01, 10.0);
  double peak = 0.0;
  for (const double th : run.theta) peak = std::max(peak, std::abs(th));
  EXPECT_NEAR(peak, 0.285, 0.02) << "the arm first swings out (reference reproduction: θ peak 0.285 at 0.38 s)";
  EXPECT_LT(std::abs(run.theta.back()), 0.02) << "θ(10 s), report reproduction 0.0025";
  EXPECT_LT(std::abs(run.alpha.back()), 1e-3);
}

TEST(FurutaSeed000, ArmSticksUntilBreakAwayAndSticksAgain) {
  // Pendulum hanging at rest, a slow command ramp: the arm is held while Kt·v < Tctf, breaks away at
  // Tctf/Kt = 0.7135 V, and comes to rest again (exactly) when the command is removed.
  auto sim = make_furuta();
  const double kt = 0.0314499, tctf = 0.0224389;
  sim->reset(0.0, std::vector<double>{0.0, 0.0, std::numbers::pi, 0.0});
  double break_v = NAN;
  for (int k = 1; k <= 1000 && std::isnan(break_v); ++k) {
    const double v = 0.001 * k;  // 1 V/s in 1 ms steps
    sim->set_inputs(std::vector<double>{v});
    sim->advance_to(k * 1e-3);
    if (sim->mode()[0] != 0) break_v = v;
    else ASSERT_EQ(sim->state()[0], 0.0) << "stuck arm moved at " << v << " V";
  }
  EXPECT_NEAR(break_v, tctf / kt, 0.0015) << "break-away command";
  EXPECT_EQ(sim->mode()[0], 1);
  sim->advance_to(sim->time() + 0.2);
  EXPECT_GT(sim->state()[1], 0.0) << "slipping forward";
  sim->set_inputs(std::vector<double>{0.0});
  sim->advance_to(sim->time() + 2.0);
  EXPECT_EQ(sim->mode()[0], 0) << "stuck again";
  EXPECT_EQ(sim->state()[1], 0.0);
  const double theta_rest = sim->state()[0];
  EXPECT_GT(theta_rest, 0.0);
  // Still stuck under a reverse command inside the reverse band (Tctr/Kt = 0.455 V) ...
  sim->set_inputs(std::vector<double>{-0.40});
  sim->advance_to(sim->time() + 0.5);
  EXPECT_EQ(sim->mode()[0], 0);
  EXPECT_EQ(sim->state()[0], theta_rest);
  // ... and slipping backwards beyond it.
  sim->set_inputs(std::vector<double>{-0.50});
  sim->advance_to(sim->time() + 0.2);
  EXPECT_LT(sim->state()[1], 0.0);
  EXPECT_LT(sim->state()[0], theta_rest);
  EXPECT_GE(sim->event_count("arm_break_forward"), 1u);
  EXPECT_GE(sim->event_count("arm_break_reverse"), 1u);
  EXPECT_GE(sim->event_count("arm_stop"), 1u);
}

TEST(FurutaSeed000, FrictionlessSwingConservesEnergy) {
  auto sim = make_furuta({{"arm_coulomb_forward_nm", 0.0}, {"arm_coulomb_reverse_nm", 0.0}, {"pendulum_coulomb_nm", 0.0},
                          {"arm_viscous_forward", 0.0}, {"arm_viscous_reverse", 0.0}, {"pendulum_viscous", 0.0}},
                         IntegratorSettings{IntegratorMethod::cvode, 1e-11, 1e-13, 1e-3, 1e-4});
  sim->reset(0.0, std::vector<double>{0.0, 3.0, 2.0, -4.0});  // arm and pendulum both moving
  const double e0 = sim->mechanical_energy();
  double worst = 0.0;
  for (int k = 1; k <= 500; ++k) {
    sim->advance_to(k * 0.01);
    worst = std::max(worst, std::abs(sim->mechanical_energy() - e0));
  }
  EXPECT_LT(worst, 1e-7 * std::max(1.0, std::abs(e0))) << "energy drift over 5 s, E0 = " << e0;
  // Hanging at rest: −2·C4 = −0.137867 J (§2.5).
  sim->reset(0.0, std::vector<double>{0.0, 0.0, std::numbers::pi, 0.0});
  EXPECT_NEAR(sim->mechanical_energy(), -0.137867, 1e-6);
}

TEST(FurutaSeed000, ActuatorChain) {
  auto sim = make_furuta();
  sim->set_inputs(std::vector<double>{5.0});
  EXPECT_EQ(sim->inputs()[0], 3.0) << "±3 V command saturation";
  sim->set_inputs(std::vector<double>{-7.0});
  EXPECT_EQ(sim->inputs()[0], -3.0);
  sim->set_inputs(std::vector<double>{std::nan("")});
  EXPECT_EQ(sim->inputs()[0], 0.0);
  sim->set_inputs(std::vector<double>{2.0});
  auto y = sim->outputs();
  EXPECT_DOUBLE_EQ(y[2], 2.0) << "1 A/V current driver";
  EXPECT_DOUBLE_EQ(y[3], 2.0 * 0.0314499);
  // At 500 rad/s the driver needs 0.04·500 + 1.85·3 = 25.55 V > 24 V: I = (24 − 20)/1.85.
  sim->set_inputs(std::vector<double>{3.0});
  sim->edit_state(std::vector<double>{0.0, 500.0, std::numbers::pi, 0.0});
  y = sim->outputs();
  EXPECT_NEAR(y[2], (24.0 - 20.0) / 1.85, 1e-12);
  sim->edit_state(std::vector<double>{0.0, -500.0, std::numbers::pi, 0.0});
  EXPECT_NEAR(sim->outputs()[2], 3.0, 1e-12) << "back-EMF helping: the driver still regulates 3 A";
}

TEST(FurutaSeed000, EncoderCounts) {
  const QuadratureEncoder theta{8000, 0.0, 1};
  EXPECT_NEAR(theta.resolution_rad(), 7.854e-4, 1e-7);
  EXPECT_EQ(theta.count(0.0), 0);
  EXPECT_EQ(theta.count(theta.resolution_rad() * 0.5), 0);
  EXPECT_EQ(theta.count(-theta.resolution_rad() * 0.5), -1);
  EXPECT_EQ(theta.count(2.0 * std::numbers::pi + 1e-9), 8000);
  // The pendulum counter zeroed at boot with the pendulum hanging: upright is half a turn away.
  const QuadratureEncoder alpha{4800, std::numbers::pi, 1};
  EXPECT_EQ(alpha.count(std::numbers::pi), 0);
  EXPECT_EQ(alpha.count(1e-9), -2400);
  EXPECT_EQ(alpha.count(std::nan("")), 0);
}

}  // namespace
}  // namespace hilbench::test
