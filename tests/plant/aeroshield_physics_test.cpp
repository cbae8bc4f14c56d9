// Physical sanity of the AeroShield model: period, energy, stoppers, rest.
#include <gtest/gtest.h>

#include <vector>

#include "aeroshield_fixture.hpp"

namespace hilbench::test {
namespace {

TEST(AeroShieldPhysics, SmallAnglePeriodMatchesLinearisation) {
  auto sim = make_aeroshield(kFrictionless, tight_cvode());
  const double b = sim->model().parameters().get("gravity_b");
  const double e = sim->model().parameters().get("gravity_offset_e");
  const double expected = 2.0 * std::numbers::pi / std::sqrt(b * std::cos(e));
  const std::vector<double> x0{1e-4, 0.0, 0.0};
  sim->reset(0.0, x0);
  // Times of downward zero crossings of θ, linearly interpolated between 0.1 ms samples.
  std::vector<double> crossings;
  double prev_t = 0.0, prev_theta = x0[0];
  for (int k = 1; k <= 100000 && crossings.size() < 11; ++k) {
    const double t = k * 1e-4;
    sim->advance_to(t);
    const double theta = sim->state()[0];
    if (prev_theta > 0.0 && theta <= 0.0) crossings.push_back(prev_t + (t - prev_t) * prev_theta / (prev_theta - theta));
    prev_t = t;
    prev_theta = theta;
  }
  ASSERT_EQ(crossings.size(), 11u);
  const double period = (crossings.back() - crossings.front()) / 10.0;
  EXPECT_NEAR(period, expected, expected * 1e-3) << "period " << period << " s, expected " << expected << " s";
}

TEST(AeroShieldPhysics, FrictionlessEnergyIsConserved) {
  auto sim = make_aeroshield(kFrictionless, tight_cvode());
  sim->reset(0.0, std::vector<double>{0.6, 0.0, 0.0});  // swings inside the stoppers
  const double e0 = sim->mechanical_energy();
  ASSERT_GT(e0, 0.0);
  double worst = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    sim->advance_to(k * 0.01);
    worst = std::max(worst, std::abs(sim->mechanical_energy() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-7) << "relative energy drift over 20 s";
}

TEST(AeroShieldPhysics, FrictionNeverAddsEnergy) {
  // Every friction term on (the identified ones plus Stribeck and air drag), no input.
  auto sim = make_aeroshield({{"sticky_ks", 0.5}, {"air_ka", 0.05}}, tight_cvode());
  sim->reset(0.0, std::vector<double>{2.0, 3.0, 0.0});
  double previous = sim->mechanical_energy();
  const double scale = previous;
  for (int k = 1; k <= 20000; ++k) {
    sim->advance_to(k * 1e-3);
    const double energy = sim->mechanical_energy();
    ASSERT_LE(energy, previous + 1e-10 * scale) << "energy rose at t = " << k * 1e-3;
    previous = energy;
  }
  EXPECT_LT(previous, 0.05 * scale) << "friction should dissipate most of the energy in 20 s";
}

TEST(AeroShieldPhysics, AtRestWithoutInputStaysExactlyZero) {
  auto sim = make_aeroshield();
  sim->set_inputs(std::vector<double>{0.0});
  for (int k = 1; k <= 1000; ++k) {
    sim->advance_to(k * 0.01);
    ASSERT_EQ(sim->state()[0], 0.0);
    ASSERT_EQ(sim->state()[1], 0.0);
  }
}

class StopperTest : public ::testing::TestWithParam<IntegratorMethod> {
 protected:
  std::unique_ptr<PlantSimulator> make() {
    IntegratorSettings s;
    s.method = GetParam();
    return make_aeroshield({}, s);
  }
};

void expect_within_stoppers(PlantSimulator& sim, double duration, double* max_deg, double* min_deg) {
  for (int k = 1; k <= static_cast<int>(duration / 1e-3); ++k) {
    sim.advance_to(k * 1e-3);
    const double deg = sim.state()[0] / kDeg;
    *max_deg = std::max(*max_deg, deg);
    *min_deg = std::min(*min_deg, deg);
    ASSERT_LE(deg, 210.1) << "t = " << k * 1e-3;
    ASSERT_GE(deg, -50.1) << "t = " << k * 1e-3;
  }
}

TEST_P(StopperTest, FullThrustStepRestsOnTheUpperStopper) {
  auto sim = make();
  sim->set_inputs(std::vector<double>{3.7});
  double max_deg = -1e9, min_deg = 1e9;
  expect_within_stoppers(*sim, 10.0, &max_deg, &min_deg);
  EXPECT_GT(max_deg, 209.9);
  EXPECT_GT(sim->event_count("impact_high"), 0u);
  EXPECT_NEAR(sim->state()[0] / kDeg, 210.0, 1e-9) << "comes to rest on the stopper";
  EXPECT_EQ(sim->mode()[0], 1) << "resting contact mode";
  // Past the top, gravity alone keeps it on the stopper, as on the real device...
  sim->set_inputs(std::vector<double>{0.0});
  sim->advance_to(sim->time() + 1.0);
  EXPECT_NEAR(sim->state()[0] / kDeg, 210.0, 1e-9);
  // ...until a hand pulls it back over the top: it leaves the stopper and falls towards rest.
  sim->set_disturbances(std::vector<double>{-0.02});
  sim->advance_to(sim->time() + 0.3);
  sim->set_disturbances(std::vector<double>{0.0});
  sim->advance_to(sim->time() + 1.0);
  EXPECT_LT(sim->state()[0] / kDeg, 200.0);
  EXPECT_GT(sim->event_count("release_high"), 0u);
}

TEST_P(StopperTest, HighSpeedStartsCannotTunnelThroughEitherStopper) {
  for (const double omega : {60.0, 300.0, -60.0, -300.0}) {
    auto sim = make();
    sim->reset(0.0, std::vector<double>{omega > 0 ? 200.0 * kDeg : -40.0 * kDeg, omega, 0.0});
    double max_deg = -1e9, min_deg = 1e9;
    expect_within_stoppers(*sim, 3.0, &max_deg, &min_deg);
    if (omega > 0) {
      EXPECT_GT(sim->event_count("impact_high"), 0u) << omega;
    } else {
      EXPECT_GT(sim->event_count("impact_low"), 0u) << omega;
    }
  }
}

TEST_P(StopperTest, BouncesThatReturnWithinOneStepAreCaught) {
  // A 100 Hz host: swings onto the low stopper, then full thrust over the top onto the high one, where the
  // rebounds shrink until they are captured. After an impact the angle is exactly on the stopper (its guard
  // is zero); a rebound too slow to leave it for a whole RK4 step used to pass back through unseen.
  auto sim = make();
  double max_deg = -1e9, min_deg = 1e9;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.01 + 1e-9;
    double u = 0.025;
    if ((t >= 1.0 && t < 1.2)) u = 2.5;
    if ((t >= 6.0 && t < 6.1) || (t >= 10.0 && t < 15.0)) u = 3.7;
    sim->set_inputs(std::vector<double>{u});
    sim->advance_to((k + 1) * 0.01);
    const double deg = sim->state()[0] / kDeg;
    max_deg = std::max(max_deg, deg);
    min_deg = std::min(min_deg, deg);
    ASSERT_LE(deg, 210.0 + 1e-9) << "t = " << (k + 1) * 0.01;
    ASSERT_GE(deg, -50.0 - 1e-9) << "t = " << (k + 1) * 0.01;
  }
  EXPECT_GT(sim->event_count("impact_low"), 0u);
  EXPECT_GT(sim->event_count("impact_high"), 1u) << "bounces";
  EXPECT_EQ(sim->mode()[0], 1) << "captured on the high stopper";
  EXPECT_NEAR(sim->state()[0] / kDeg, 210.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Integrators, StopperTest,
                         ::testing::Values(IntegratorMethod::cvode, IntegratorMethod::arkode, IntegratorMethod::rk4),
                         [](const auto& info) { return std::string(integrator_method_name(info.param)); });

TEST(AeroShieldPhysics, ThrustOnlyPushesOneWay) {
  auto sim = make_aeroshield();
  sim->set_inputs(std::vector<double>{-2.0});  // conditioned to 0 V: no reverse thrust
  EXPECT_EQ(sim->inputs()[0], 0.0);
  sim->set_inputs(std::vector<double>{9.0});
  EXPECT_EQ(sim->inputs()[0], 3.7);
}

TEST(AeroShieldPhysics, ExternalTorqueUsesTheInertia) {
  auto sim = make_aeroshield(kFrictionless, tight_cvode());
  const double inertia = sim->model().parameters().get("inertia_kg_m2");
  sim->set_disturbances(std::vector<double>{1e-4});
  sim->advance_to(1e-3);
  // θ̇ ≈ (τ/J)·t for a short push from rest.
  EXPECT_NEAR(sim->state()[1], 1e-4 / inertia * 1e-3, 1e-4 / inertia * 1e-3 * 1e-2);
}

}  // namespace
}  // namespace hilbench::test
