#pragma once
// Fixed-step classical Runge-Kutta backend, kept for comparison in benchmarks (and as a cross-check of
// the CVODE path). Guard crossings are located by bisection on the step length.
#include <vector>

#include "integrator.hpp"

namespace hilbench {

class Rk4Integrator final : public Integrator {
 public:
  Rk4Integrator(const PlantModel& model, const IntegratorSettings& settings);

  void restart(double t, std::span<const double> x, const EvalContext& ctx) override;
  AdvanceResult advance(double t_end, const EvalContext& ctx) override;
  [[nodiscard]] std::span<const double> state() const override { return x_; }
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override { return stats_; }

 private:
  void step(const EvalContext& ctx, double t, std::span<const double> x, double h, std::span<double> out);
  // Index of the first guard that crossed zero in its direction between g_before and g_after.
  [[nodiscard]] std::optional<std::size_t> crossed(std::span<const double> before, std::span<const double> after) const;

  const PlantModel& model_;
  double h_;
  std::size_t n_;
  double t_ = 0.0;
  std::vector<double> x_, trial_, k1_, k2_, k3_, k4_, tmp_, g_before_, g_after_;
  IntegratorStats stats_{};
};

}  // namespace hilbench
