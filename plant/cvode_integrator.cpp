#include "cvode_integrator.hpp"

#include <cmath>
#include <stdexcept>

namespace hilbench {

namespace {
std::span<const double> view(N_Vector v, std::size_t n) { return {N_VGetArrayPointer(v), n}; }
std::span<double> mutable_view(N_Vector v, std::size_t n) { return {N_VGetArrayPointer(v), n}; }
}  // namespace

CvodeIntegrator::CvodeIntegrator(const PlantModel& model, const IntegratorSettings& settings)
    : model_(model),
      settings_(settings),
      n_(model.state_specs().size()),
      guard_count_(model.guard_specs().size()),
      jac_scratch_(n_ * n_),
      roots_found_(guard_count_) {
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0) throw std::runtime_error("CVODE: SUNContext_Create failed");
  sunctx_.reset(context);
  y_.reset(N_VNew_Serial(static_cast<sunindextype>(n_), context));
  matrix_.reset(SUNDenseMatrix(static_cast<sunindextype>(n_), static_cast<sunindextype>(n_), context));
  if (!y_ || !matrix_) throw std::runtime_error("CVODE: allocation failed");
  solver_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), context));
  cvode_.reset(CVodeCreate(CV_BDF, context));
  if (!solver_ || !cvode_) throw std::runtime_error("CVODE: allocation failed");
  void* mem = cvode_.get();
  check(CVodeSetErrHandlerFn(mem, &CvodeIntegrator::error_callback, this), "CVodeSetErrHandlerFn");
  N_VConst(0.0, y_.get());
  check(CVodeInit(mem, &CvodeIntegrator::rhs_callback, 0.0, y_.get()), "CVodeInit");
  check(CVodeSetUserData(mem, this), "CVodeSetUserData");
  check(CVodeSStolerances(mem, settings_.rtol, settings_.atol), "CVodeSStolerances");
  check(CVodeSetLinearSolver(mem, solver_.get(), matrix_.get()), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem, &CvodeIntegrator::jacobian_callback), "CVodeSetJacFn");
  check(CVodeSetMaxStep(mem, settings_.max_step_s), "CVodeSetMaxStep");
  check(CVodeSetMaxNumSteps(mem, 100000), "CVodeSetMaxNumSteps");
  if (guard_count_ > 0) {
    check(CVodeRootInit(mem, static_cast<int>(guard_count_), &CvodeIntegrator::guard_callback), "CVodeRootInit");
    std::vector<int> directions;
    for (const auto& g : model.guard_specs()) directions.push_back(g.direction);
    check(CVodeSetRootDirection(mem, directions.data()), "CVodeSetRootDirection");
    // A guard may legitimately sit at zero right after an event (the pendulum leaves the stopper from
    // exactly its angle); that is expected, not worth a warning.
    check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }
}

void CvodeIntegrator::check(int flag, const char* call) {
  if (flag >= 0) return;
  std::string message = std::string(call) + " failed: " + CVodeGetReturnFlagName(flag);
  if (!last_error_.empty()) message += " (" + last_error_ + ")";
  last_error_.clear();
  throw std::runtime_error("CVODE: " + message);
}

void CvodeIntegrator::error_callback(int, const char* module, const char* function, char* message, void* self) {
  auto* me = static_cast<CvodeIntegrator*>(self);
  me->last_error_ = std::string(module) + "/" + function + ": " + message;
}

int CvodeIntegrator::rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
  auto* me = static_cast<CvodeIntegrator*>(self);
  EvalContext ctx = *me->ctx_;
  ctx.t = t;
  me->model_.derivatives(ctx, view(y, me->n_), mutable_view(ydot, me->n_));
  return 0;
}

int CvodeIntegrator::jacobian_callback(sunrealtype t, N_Vector y, N_Vector, SUNMatrix jac, void* self, N_Vector,
                                       N_Vector, N_Vector) {
  auto* me = static_cast<CvodeIntegrator*>(self);
  EvalContext ctx = *me->ctx_;
  ctx.t = t;
  me->model_.jacobian(ctx, view(y, me->n_), me->jac_scratch_);
  for (std::size_t r = 0; r < me->n_; ++r) {
    for (std::size_t c = 0; c < me->n_; ++c) {
      SM_ELEMENT_D(jac, static_cast<sunindextype>(r), static_cast<sunindextype>(c)) = me->jac_scratch_[r * me->n_ + c];
    }
  }
  return 0;
}

int CvodeIntegrator::guard_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* self) {
  auto* me = static_cast<CvodeIntegrator*>(self);
  EvalContext ctx = *me->ctx_;
  ctx.t = t;
  me->model_.guards(ctx, view(y, me->n_), {g, me->guard_count_});
  return 0;
}

void CvodeIntegrator::restart(double t, std::span<const double> x, const EvalContext& ctx) {
  // CVODE's counters restart at each ReInit; keep running totals through them.
  const IntegratorStats so_far = stats();
  extra_ = {so_far.steps, so_far.rhs_evaluations, so_far.restarts + 1};
  ctx_ = &ctx;
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(y_.get()));
  t_ = t;
  check(CVodeReInit(cvode_.get(), t, y_.get()), "CVodeReInit");
}

AdvanceResult CvodeIntegrator::advance(double t_end, const EvalContext& ctx) {
  ctx_ = &ctx;
  if (t_end <= t_) return {t_, std::nullopt};
  // No stop time: CVODE may step beyond t_end and return the interpolated state there. That is exact
  // to the tolerance even if the input then changes at t_end, because every change restarts CVODE from
  // the interpolated state; forcing a step boundary at each sample would cost 3x the steps.
  double reached = t_;
  const int flag = CVode(cvode_.get(), t_end, y_.get(), &reached, CV_NORMAL);
  check(flag, "CVode");
  t_ = reached;
  if (flag == CV_ROOT_RETURN) {
    check(CVodeGetRootInfo(cvode_.get(), roots_found_.data()), "CVodeGetRootInfo");
    for (std::size_t i = 0; i < guard_count_; ++i) {
      if (roots_found_[i] != 0) return {t_, i};
    }
  }
  t_ = t_end;
  return {t_, std::nullopt};
}

std::span<const double> CvodeIntegrator::state() const { return view(y_.get(), n_); }

IntegratorStats CvodeIntegrator::stats() const {
  long steps = 0, rhs = 0;
  CVodeGetNumSteps(cvode_.get(), &steps);
  CVodeGetNumRhsEvals(cvode_.get(), &rhs);
  return {extra_.steps + static_cast<std::uint64_t>(steps), extra_.rhs_evaluations + static_cast<std::uint64_t>(rhs),
          extra_.restarts};
}

}  // namespace hilbench
