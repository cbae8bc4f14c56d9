#pragma once
// CVODE backend: variable-order BDF with Newton iteration and a dense direct linear solver fed by the
// model's exact (automatic-differentiation) Jacobian; guard events by CVODE's root finder.
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "integrator.hpp"

namespace hilbench {

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const PlantModel& model, const IntegratorSettings& settings);
  ~CvodeIntegrator() override = default;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void restart(double t, std::span<const double> x, const EvalContext& ctx) override;
  AdvanceResult advance(double t_end, const EvalContext& ctx) override;
  [[nodiscard]] std::span<const double> state() const override;
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override;

 private:
  static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static int jacobian_callback(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* self, N_Vector,
                               N_Vector, N_Vector);
  static int guard_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* self);
  static void error_callback(int code, const char* module, const char* function, char* message, void* self);
  void check(int flag, const char* call);

  const PlantModel& model_;
  IntegratorSettings settings_;
  std::size_t n_;
  std::size_t guard_count_;
  const EvalContext* ctx_ = nullptr;  // the context of the interval being integrated
  double t_ = 0.0;
  std::string last_error_;
  IntegratorStats extra_{};
  std::vector<double> jac_scratch_;
  std::vector<int> roots_found_;

  // RAII owners of the SUNDIALS objects, declared in creation order so they are freed in reverse.
  struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
  struct VectorDeleter { void operator()(N_Vector v) const { N_VDestroy(v); } };
  struct MatrixDeleter { void operator()(SUNMatrix m) const { SUNMatDestroy(m); } };
  struct SolverDeleter { void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); } };
  struct CvodeDeleter { void operator()(void* mem) const { CVodeFree(&mem); } };
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> sunctx_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y_;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> matrix_;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> solver_;
  std::unique_ptr<void, CvodeDeleter> cvode_;
};

}  // namespace hilbench
