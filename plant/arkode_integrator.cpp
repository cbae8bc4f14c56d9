#include "arkode_integrator.hpp"

#include <arkode/arkode_erkstep.h>

#include <cstdlib>
#include <stdexcept>

namespace hilbench {

namespace {
std::span<const double> arkode_view(N_Vector v, std::size_t n) { return {N_VGetArrayPointer(v), n}; }
std::span<double> arkode_mutable_view(N_Vector v, std::size_t n) { return {N_VGetArrayPointer(v), n}; }
}  // namespace

void ArkodeIntegrator::ArkodeDeleter::operator()(void* mem) const { ERKStepFree(&mem); }

ArkodeIntegrator::ArkodeIntegrator(const PlantModel& model, const IntegratorSettings& settings)
    : model_(model),
      settings_(settings),
      n_(model.state_specs().size()),
      guard_count_(model.guard_specs().size()),
      roots_found_(guard_count_) {
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0) throw std::runtime_error("ARKODE: SUNContext_Create failed");
  sunctx_.reset(context);
  y_.reset(N_VNew_Serial(static_cast<sunindextype>(n_), context));
  if (!y_) throw std::runtime_error("ARKODE: allocation failed");
  N_VConst(0.0, y_.get());
  // Fused vector operations: each stage is one linear combination over a 3..6-element vector; fused, that
  // is one call instead of one per term.
  N_VEnableFusedOps_Serial(y_.get(), SUNTRUE);
  arkode_.reset(ERKStepCreate(&ArkodeIntegrator::rhs_callback, 0.0, y_.get(), context));
  if (!arkode_) throw std::runtime_error("ARKODE: ERKStepCreate failed");
  void* mem = arkode_.get();
  check(ERKStepSetErrHandlerFn(mem, &ArkodeIntegrator::error_callback, this), "ERKStepSetErrHandlerFn");
  check(ERKStepSetUserData(mem, this), "ERKStepSetUserData");
  check(ERKStepSetTableName(mem, settings_.arkode_table.c_str()), "ERKStepSetTableName");
  check(ERKStepSStolerances(mem, settings_.arkode_rtol, settings_.arkode_atol), "ERKStepSStolerances");
  check(ERKStepSetMaxStep(mem, settings_.arkode_max_step_s), "ERKStepSetMaxStep");
  check(ERKStepSetMaxNumSteps(mem, 100000), "ERKStepSetMaxNumSteps");
  if (guard_count_ > 0) {
    check(ERKStepRootInit(mem, static_cast<int>(guard_count_), &ArkodeIntegrator::guard_callback), "ERKStepRootInit");
    std::vector<int> directions;
    for (const auto& g : model.guard_specs()) directions.push_back(g.direction);
    check(ERKStepSetRootDirection(mem, directions.data()), "ERKStepSetRootDirection");
    // As for CVODE: a guard sitting at zero right after its event (leaving a stopper from exactly its
    // angle) is expected, not worth a warning; the root finder ignores it until it moves off zero.
    check(ERKStepSetNoInactiveRootWarn(mem), "ERKStepSetNoInactiveRootWarn");
  }
}

void ArkodeIntegrator::check(int flag, const char* call) {
  if (flag >= 0) return;
  std::string message = std::string(call) + " failed: ";
  // ERKStepGetReturnFlagName returns a string the caller owns.
  if (char* name = ERKStepGetReturnFlagName(flag)) {
    message += name;
    std::free(name);
  } else {
    message += std::to_string(flag);
  }
  if (!last_error_.empty()) message += " (" + last_error_ + ")";
  last_error_.clear();
  throw std::runtime_error("ARKODE: " + message);
}

void ArkodeIntegrator::error_callback(int, const char* module, const char* function, char* message, void* self) {
  auto* me = static_cast<ArkodeIntegrator*>(self);
  me->last_error_ = std::string(module) + "/" + function + ": " + message;
}

int ArkodeIntegrator::rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
  auto* me = static_cast<ArkodeIntegrator*>(self);
  EvalContext ctx = *me->ctx_;
  ctx.t = t;
  me->model_.derivatives(ctx, arkode_view(y, me->n_), arkode_mutable_view(ydot, me->n_));
  return 0;
}

int ArkodeIntegrator::guard_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* self) {
  auto* me = static_cast<ArkodeIntegrator*>(self);
  EvalContext ctx = *me->ctx_;
  ctx.t = t;
  me->model_.guards(ctx, arkode_view(y, me->n_), {g, me->guard_count_});
  return 0;
}

void ArkodeIntegrator::restart(double t, std::span<const double> x, const EvalContext& ctx) {
  ++restarts_;
  ctx_ = &ctx;
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(y_.get()));
  t_ = t;
  // Reset (not ReInit): the counters are kept; the next step re-evaluates the right-hand side at the new
  // state and checks the guards there (a guard at zero is inactive). Reset alone would estimate a first
  // step size again (a few right-hand sides); the step the controller proposed last is a better start
  // (measured on the AeroShield stopper run, seed 3: 3 % fewer right-hand sides, no larger error).
  double h = 0.0;
  if (restarts_ > 1) check(ERKStepGetCurrentStep(arkode_.get(), &h), "ERKStepGetCurrentStep");
  check(ERKStepReset(arkode_.get(), t, y_.get()), "ERKStepReset");
  if (h > 0.0) check(ERKStepSetInitStep(arkode_.get(), h), "ERKStepSetInitStep");
}

AdvanceResult ArkodeIntegrator::advance(double t_end, const EvalContext& ctx) {
  ctx_ = &ctx;
  if (t_end <= t_) return {t_, std::nullopt};
  void* mem = arkode_.get();
  check(ERKStepSetStopTime(mem, t_end), "ERKStepSetStopTime");
  double reached = t_;
  const int flag = ERKStepEvolve(mem, t_end, y_.get(), &reached, ARK_NORMAL);
  check(flag, "ERKStepEvolve");
  if (flag == ARK_ROOT_RETURN) {
    t_ = reached;
    check(ERKStepGetRootInfo(mem, roots_found_.data()), "ERKStepGetRootInfo");
    for (std::size_t i = 0; i < guard_count_; ++i) {
      if (roots_found_[i] != 0) return {t_, i};
    }
  }
  t_ = t_end;
  return {t_, std::nullopt};
}

std::span<const double> ArkodeIntegrator::state() const { return arkode_view(y_.get(), n_); }

IntegratorStats ArkodeIntegrator::stats() const {
  long steps = 0, rhs = 0;
  ERKStepGetNumSteps(arkode_.get(), &steps);
  ERKStepGetNumRhsEvals(arkode_.get(), &rhs);
  return {static_cast<std::uint64_t>(steps), static_cast<std::uint64_t>(rhs), restarts_};
}

}  // namespace hilbench
