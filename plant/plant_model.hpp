#pragma once
// The plant interface (Drake-style: explicit continuous state, discrete mode, inputs, disturbances,
// parameters, outputs). Physics lives behind this interface and never sees bytes or wall time.
//
// A model is a hybrid system:  x' = f(t, x, u, d; mode, p)  between events; guard functions g_i(t, x, ...)
// whose zero crossings (found by the integrator's root finder) are handed to on_event(), which may jump
// x and change the discrete mode (a stopper impact, a stick/slip switch).
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "parameter_schema.hpp"

namespace hilbench {

class ParameterSensitivity;  // parameter_sensitivity.hpp

struct SignalSpec {
  std::string name;
  std::string unit;
  std::string meaning;
};

// Everything except the continuous state that the right-hand side depends on.
struct EvalContext {
  double t = 0.0;
  std::span<const double> u;     // physical inputs (volts, ...), in input_specs() order
  std::span<const double> d;     // external disturbances (torques, ...), in disturbance_specs() order
  std::span<const int> mode;     // discrete state, model-defined meaning
};

// Which way a guard crossing counts: +1 rising only, -1 falling only, 0 both. A directed guard found on
// its event side after a discontinuous change (g < 0 for -1, g > 0 for +1) fires at once.
struct GuardSpec {
  std::string name;
  int direction = 0;
};

// What a tap on the device changes: an angular velocity state, and the inertia that turns an impulse
// (N m s) into a change of it.
struct TapTarget {
  std::size_t position_state = 0;  // what a hand holding the device fixes
  std::size_t velocity_state = 0;
  double inertia_kg_m2 = 1.0;
};

// A named steady state a model is analysed about (`hilbench linearize --at NAME`): the state, the held
// inputs and disturbances there, and the discrete mode to evaluate the right-hand side in. A model whose
// dynamics are not smooth at the point (stick–slip friction at zero velocity) names a mode whose
// right-hand side is the smooth approximation its source linearised.
struct OperatingPoint {
  std::string name;
  std::string meaning;
  std::vector<double> state;         // in state_specs() order
  std::vector<double> inputs;        // in input_specs() order
  std::vector<double> disturbances;  // in disturbance_specs() order
  std::vector<int> mode;             // empty: initial_mode()
};

class PlantModel {
 public:
  virtual ~PlantModel() = default;

  [[nodiscard]] virtual std::string model_name() const = 0;
  [[nodiscard]] virtual std::span<const SignalSpec> state_specs() const = 0;
  [[nodiscard]] virtual std::span<const SignalSpec> input_specs() const = 0;
  [[nodiscard]] virtual std::span<const SignalSpec> disturbance_specs() const = 0;
  [[nodiscard]] virtual std::span<const SignalSpec> output_specs() const = 0;
  [[nodiscard]] virtual std::span<const ParameterSpec> parameter_specs() const = 0;

  [[nodiscard]] virtual ParameterSet& parameters() = 0;
  [[nodiscard]] virtual const ParameterSet& parameters() const = 0;
  // Called after parameters change so models can refresh derived constants.
  virtual void parameters_changed() {}

  // Number of discrete mode variables and their initial values.
  [[nodiscard]] virtual std::vector<int> initial_mode() const { return {}; }

  // Clamp/condition a physical input to what the actuator can deliver (e.g. 0..3.7 V).
  virtual void condition_inputs(std::span<double> u) const { (void)u; }

  virtual void derivatives(const EvalContext& ctx, std::span<const double> x, std::span<double> xdot) const = 0;
  // Row-major n x n matrix d f / d x.
  virtual void jacobian(const EvalContext& ctx, std::span<const double> x, std::span<double> jac) const = 0;

  [[nodiscard]] virtual std::span<const GuardSpec> guard_specs() const { return {}; }
  virtual void guards(const EvalContext& ctx, std::span<const double> x, std::span<double> g) const {
    (void)ctx, (void)x, (void)g;
  }
  // A guard crossed zero; may change x and the mode. Returns true if anything changed (the integrator
  // must then restart from the new state).
  virtual bool on_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const {
    (void)guard, (void)ctx, (void)x, (void)mode;
    return false;
  }
  // The same for an event the integrator's root finder located (its instant depends on the trajectory),
  // as opposed to one fired where a restart found its guard already past zero (an input change: a fixed
  // instant). The jump is the same; only a model carrying parameter sensitivities (SensitivityPlant)
  // treats them differently, as the instant of a located event moves with the parameters.
  virtual bool on_located_event(std::size_t guard, EvalContext& ctx, std::span<double> x, std::span<int> mode) const {
    return on_event(guard, ctx, x, mode);
  }
  // Makes a state consistent with the mode after an external edit (a tap or a hold release).
  virtual void on_state_edited(std::span<double> x, std::span<int> mode) const { (void)x, (void)mode; }

  virtual void outputs(const EvalContext& ctx, std::span<const double> x, std::span<double> y) const = 0;

  // The state a hand's tap changes; none for a model that cannot be tapped.
  [[nodiscard]] virtual std::optional<TapTarget> tap_target() const { return std::nullopt; }

  // The named operating points this model can be linearised about; none by default.
  [[nodiscard]] virtual std::vector<OperatingPoint> operating_points() const { return {}; }

  // The derivatives of the model's equations with respect to its parameters, for forward sensitivities
  // (`hilbench identify`'s exact Jacobian); nullptr for a model that does not provide them.
  [[nodiscard]] virtual const ParameterSensitivity* parameter_sensitivity() const { return nullptr; }
  [[nodiscard]] virtual ParameterSensitivity* parameter_sensitivity() { return nullptr; }

  // Mechanical energy in joules (for conservation checks); NaN if the model does not define one.
  [[nodiscard]] virtual double mechanical_energy(std::span<const double> x) const = 0;
};

[[nodiscard]] std::size_t index_of_signal(std::span<const SignalSpec> specs, const std::string& name);

}  // namespace hilbench
