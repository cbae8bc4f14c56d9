#pragma once
// Fixed-step classical Runge-Kutta backend: the presets' default (fastest of the three backends at 1e-5 rad
// on every preset, bench-integrators), and a cross-check of the CVODE path. Guard crossings are located by
// bisection on the step length; a guard is only checked at step ends, so rk4_step_s also bounds how short
// an excursion through a guard can be caught. An advance() target between two steps is reached by taking
// the step whole and interpolating (advance()).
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
  // Replaces guard values that are exactly zero at the start of a step by the sign they move to.
  void departure_values(const EvalContext& ctx, std::span<double> g);
  // The state at t inside the step taken ahead (ahead_), into x_.
  void interpolate(double t);
  // Index of the first guard that crossed zero in its direction between g_before and g_after.
  [[nodiscard]] std::optional<std::size_t> crossed(std::span<const double> before, std::span<const double> after) const;

  const PlantModel& model_;
  double h_;
  std::size_t n_;
  double t_ = 0.0;
  std::vector<double> x_, trial_, k1_, k2_, k3_, k4_, tmp_, g_before_, g_after_, x_departure_, g_departure_;
  // A step taken past the last advance() target (see advance()): from (ahead_t0_, ahead_x0_) to
  // ahead_x1_ at ahead_t0_ + h_, with its stages for interpolation; x_ and t_ are the target's.
  bool ahead_ = false;
  double ahead_t0_ = 0.0;
  std::vector<double> ahead_x0_, ahead_x1_, ahead_k1_, ahead_k2_, ahead_k3_, ahead_k4_;
  IntegratorStats stats_{};
};

}  // namespace hilbench
