// CVODE and RK4 agree with each other on a driven run, and CVODE's Jacobian is the exact derivative.
#include <gtest/gtest.h>

#include "aeroshield_fixture.hpp"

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

}  // namespace
}  // namespace hilbench::test
