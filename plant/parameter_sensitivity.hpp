#pragma once
// Forward sensitivities of a hybrid plant's trajectory with respect to its parameters, s = ∂x/∂p (n × np):
// what `hilbench identify` needs for the exact Jacobian of a simulated output. Between events
//
//   ṡ = f_x s + f_p
//
// which a model supplies from the same templated right-hand side it simulates with, by forward-mode
// automatic differentiation along directions (autodiff_plant.hpp). At an event the sensitivities jump
// (Hiskens and Pai, "Trajectory sensitivity analysis of hybrid systems", IEEE TCAS-I 47(2), 2000):
//
//   s⁺ = h_x s⁻ − (f⁺ − h_x f⁻) τ_p,    τ_p = −(g_x s⁻ + g_p) / (g_x f⁻)
//
// g the guard, h the jump map (x⁺ = h(x⁻)), f⁻ and f⁺ the right-hand side before and after, τ_p how the
// event's instant moves with p. An event the integrator did not locate (a restart found its guard already
// past zero: an input change put it there) happens at that fixed instant: τ_p = 0. A jump map that
// depends on a parameter (h_p: a stopper's angle, a restitution coefficient) is not differentiated: the
// model marks such parameters not differentiable and the caller falls back to finite differences.
#include <cstddef>
#include <span>

#include "plant_model.hpp"

namespace hilbench {

class ParameterSensitivity {
 public:
  virtual ~ParameterSensitivity() = default;

  // Whether the model's sensitivities cover schema parameter `index`: it enters only the right-hand side
  // and the guards' values, not an event's jump map or the input conditioning.
  [[nodiscard]] virtual bool differentiable(std::size_t index) const = 0;

  // Fixes the parameters the sensitivities are taken with respect to (schema indices, each
  // differentiable(); at most kMaxSensitivityDirections − 1) and takes their current values: called again
  // whenever the parameters change, before sensitivity_rhs().
  virtual void seed_parameters(std::span<const std::size_t> params) = 0;
  // ẋ = f and ṡ = f_x s + f_p at (ctx, x) for the seeded parameters (s and sdot n × np, row-major), from
  // one evaluation: xdot is the value part, the same floating-point operations as derivatives() (the
  // caller relies on it being bit for bit the model's own right-hand side; tested).
  virtual void sensitivity_rhs(const EvalContext& ctx, std::span<const double> x, std::span<const double> s,
                               std::span<double> xdot, std::span<double> sdot) const = 0;

  // The derivative of guard `guard`'s value along m directions of (x, p), for events: direction j moves
  // the state by column j of dx (n × m, row-major) and the parameters `params` (schema indices) by column
  // j of dp (params.size() × m); out (m) = g_x dx + g_p dp, in the mode of ctx.
  virtual void guard_directional(std::size_t guard, const EvalContext& ctx, std::span<const double> x,
                                 std::span<const double> dx, std::span<const std::size_t> params,
                                 std::span<const double> dp, std::size_t m, std::span<double> out) const = 0;
  // Applies the jump map's derivative h_x to the columns of v (n × m, in place): the event of `guard`
  // taken from x_minus in the mode of `before`, landing in the mode of `after`.
  virtual void jump_tangent(std::size_t guard, const EvalContext& before, std::span<const double> x_minus,
                            const EvalContext& after, std::span<double> v, std::size_t m) const = 0;
};

// The jump of s (n × params.size(), row-major, in place) at the event of `guard`, which took x_minus in
// the mode of `before` to x_plus in the mode of `after`; `located`: the integrator found its instant.
void jump_sensitivities(const PlantModel& model, const ParameterSensitivity& sensitivity, std::size_t guard, bool located,
                        const EvalContext& before, std::span<const double> x_minus, const EvalContext& after,
                        std::span<const double> x_plus, std::span<const std::size_t> params, std::span<double> s);

}  // namespace hilbench
