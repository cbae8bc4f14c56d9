#pragma once
#include <span>

namespace hilbench {

// NRMSE fit in percent, as in MATLAB's compare(): 100·(1 − ‖y − ŷ‖ / ‖y − mean(y)‖).
[[nodiscard]] double nrmse_fit_percent(std::span<const double> measured, std::span<const double> simulated);
[[nodiscard]] double max_abs_difference(std::span<const double> a, std::span<const double> b);

}  // namespace hilbench
