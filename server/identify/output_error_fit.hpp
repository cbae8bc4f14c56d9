#pragma once
// Levenberg–Marquardt (Eigen's MINPACK port) on the output-error problem, from several starts so that a
// local minimum is not reported as the answer, with the statistics of the best: standard errors and
// correlations from the Gauss–Newton covariance σ²(JᵀJ)⁻¹ at the optimum (J in the parameters' own
// units). The residuals of an output-error fit are correlated in time, so these standard errors are a
// lower bound on the real uncertainty; a correlation near ±1 says the data cannot separate two parameters.
#include <cstdint>
#include <string>
#include <vector>

#include "bounded_parameter.hpp"
#include "output_error.hpp"

namespace hilbench {

struct FitSettings {
  int starts = 4;             // the given start, then starts drawn around it
  std::uint64_t seed = 1;     // of the drawn starts
  double start_spread = 0.5;  // sd of a drawn start in the optimiser's coordinate (≈ ×/÷ 1.65 for a positive one)
  int max_iterations = 60;    // per start
};

struct StartOutcome {
  std::vector<double> start, value;
  double cost = 0.0;   // ½ Σ r² of the weighted residuals
  int iterations = 0;
  std::string status;  // "converged", "iteration limit", "simulation failed: ..."
};

struct FitResult {
  std::vector<BoundedParameter> params;
  std::vector<double> value, std_error;               // std_error NaN where JᵀJ is singular
  std::vector<std::vector<double>> correlation;
  double cost = 0.0;
  double residual_sd = 0.0;  // of the weighted residuals, σ
  int iterations = 0;        // of the best start
  std::size_t best_start = 0;
  std::vector<StartOutcome> starts;
  std::string gradient;      // gradient_name() of the problem
};

// Jacobian of the weighted residuals with respect to the parameters (their own units), row-major,
// residual_count() × params.size(): from the problem's forward sensitivities when it has them, else by
// central differences in the optimiser's coordinate.
[[nodiscard]] std::vector<double> residual_jacobian(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params,
                                                    const std::vector<double>& values);
// The same by central differences always (the fallback, and the check of the sensitivities), with
// step step_z in the optimiser's coordinate (the fit's: 1e-4, a relative 1e-4 of a positive parameter).
inline constexpr double kCentralDifferenceStepZ = 1e-4;
[[nodiscard]] std::vector<double> central_difference_jacobian(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params,
                                                              const std::vector<double>& values, double step_z = kCentralDifferenceStepZ);
// "sensitivity" or "central-difference": how the fit differentiates `problem`.
[[nodiscard]] const char* gradient_name(const OutputErrorProblem& problem);

// The parameters the data does not determine at `values`: those the simulated output does not depend
// on, and those in a combination it does not depend on (a near-null direction of the normalised
// Jacobian). Empty if all are identifiable.
[[nodiscard]] std::vector<std::string> unidentifiable_parameters(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params,
                                                                 const std::vector<double>& values);

[[nodiscard]] FitResult fit_output_error(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params,
                                         const FitSettings& settings);

}  // namespace hilbench
