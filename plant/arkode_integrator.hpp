#pragma once
// ARKODE ERKStep backend: an explicit adaptive Runge–Kutta pair (the plant file's arkode_table, Cash–Karp
// 5(4) by default) with error control, and guard events by ARKODE's root finder with the same semantics
// as the CVODE backend (directions, a guard sitting at zero after an event is not a crossing).
//
// Why an explicit method beside CVODE: these plants are not stiff at the accuracy they are run at, and
// the bench restarts the integrator at every new input (each command the MCU receives). CVODE pays for a
// restart with a first-order BDF step, a new Jacobian and a re-grown order; an ERK method has no order to
// re-grow, and restart() hands the step size the controller had reached to the next step
// (ERKStepSetInitStep), so a restart costs no start-up step estimate either.
//
// Steps end exactly at every advance() target (a stop time): the next input change restarts from that
// state anyway, so stepping beyond it and interpolating back would only add interpolation error and
// wasted stages.
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "integrator.hpp"

namespace hilbench {

class ArkodeIntegrator final : public Integrator {
 public:
  ArkodeIntegrator(const PlantModel& model, const IntegratorSettings& settings);
  ~ArkodeIntegrator() override = default;
  ArkodeIntegrator(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator& operator=(const ArkodeIntegrator&) = delete;

  void restart(double t, std::span<const double> x, const EvalContext& ctx) override;
  AdvanceResult advance(double t_end, const EvalContext& ctx) override;
  [[nodiscard]] std::span<const double> state() const override;
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override;

 private:
  static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static int guard_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* self);
  static void error_callback(int code, const char* module, const char* function, char* message, void* self);
  void check(int flag, const char* call);

  const PlantModel& model_;
  IntegratorSettings settings_;
  std::size_t n_;
  std::size_t guard_count_;
  const EvalContext* ctx_ = nullptr;  // the context of the interval being integrated
  double t_ = 0.0;
  std::uint64_t restarts_ = 0;
  std::string last_error_;
  std::vector<int> roots_found_;

  // RAII owners of the SUNDIALS objects, declared in creation order so they are freed in reverse.
  struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
  struct VectorDeleter { void operator()(N_Vector v) const { N_VDestroy(v); } };
  struct ArkodeDeleter { void operator()(void* mem) const; };
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> sunctx_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y_;
  std::unique_ptr<void, ArkodeDeleter> arkode_;
};

}  // namespace hilbench
