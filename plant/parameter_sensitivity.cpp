#include "parameter_sensitivity.hpp"

#include <cmath>
#include <vector>

namespace hilbench {

void jump_sensitivities(const PlantModel& model, const ParameterSensitivity& sensitivity, std::size_t guard, bool located,
                        const EvalContext& before, std::span<const double> x_minus, const EvalContext& after,
                        std::span<const double> x_plus, std::span<const std::size_t> params, std::span<double> s) {
  const std::size_t n = x_minus.size(), np = params.size(), m = np + 1;
  std::vector<double> f_minus(n), f_plus(n);
  model.derivatives(before, x_minus, f_minus);
  model.derivatives(after, x_plus, f_plus);
  // The directions [s | f⁻]: the guard's change with each parameter along the trajectory's sensitivity,
  // and its rate along the flow; the jump map's derivative takes both.
  std::vector<double> t(n * m);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < np; ++j) t[i * m + j] = s[i * np + j];
    t[i * m + np] = f_minus[i];
  }
  std::vector<double> tau(np, 0.0);
  if (located) {
    std::vector<double> dp(np * m, 0.0);
    for (std::size_t j = 0; j < np; ++j) dp[j * m + j] = 1.0;
    std::vector<double> dg(m);
    sensitivity.guard_directional(guard, before, x_minus, t, params, dp, m, dg);
    // A guard reached with zero rate (grazing) has no differentiable instant; its jump term is left out.
    if (const double rate = dg[np]; rate != 0.0 && std::isfinite(rate)) {
      for (std::size_t j = 0; j < np; ++j) tau[j] = -dg[j] / rate;
    }
  }
  sensitivity.jump_tangent(guard, before, x_minus, after, t, m);
  for (std::size_t i = 0; i < n; ++i) {
    const double kink = f_plus[i] - t[i * m + np];  // f⁺ − h_x f⁻
    for (std::size_t j = 0; j < np; ++j) s[i * np + j] = t[i * m + j] - kink * tau[j];
  }
}

}  // namespace hilbench
