#pragma once
// Integrates a PlantModel across one zero-order-hold interval of its inputs, stopping at guard events.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "integrator_settings.hpp"
#include "plant_model.hpp"

namespace hilbench {

struct AdvanceResult {
  double t = 0.0;                    // time reached
  std::optional<std::size_t> guard;  // set if the advance stopped at this guard's zero crossing
};

struct IntegratorStats {
  std::uint64_t steps = 0;
  std::uint64_t rhs_evaluations = 0;
  std::uint64_t restarts = 0;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // (Re)starts from (t, x). Needed whenever x jumps or the inputs, disturbances or mode change: the
  // right-hand side is only smooth inside one such interval.
  virtual void restart(double t, std::span<const double> x, const EvalContext& ctx) = 0;
  // Advances towards t_end with ctx held constant; returns early at the first guard crossing.
  virtual AdvanceResult advance(double t_end, const EvalContext& ctx) = 0;
  [[nodiscard]] virtual std::span<const double> state() const = 0;
  [[nodiscard]] virtual double time() const = 0;
  [[nodiscard]] virtual IntegratorStats stats() const = 0;
};

[[nodiscard]] std::unique_ptr<Integrator> make_integrator(const PlantModel& model, const IntegratorSettings& settings);

}  // namespace hilbench
