#include "output_error_fit.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "core/config_error.hpp"
#include "core/random_source.hpp"

namespace hilbench {

namespace {

std::vector<double> values_of(const std::vector<BoundedParameter>& params, const Eigen::VectorXd& z) {
  std::vector<double> v;
  for (std::size_t i = 0; i < params.size(); ++i) v.push_back(params[i].to_value(z[static_cast<Eigen::Index>(i)]));
  return v;
}

Eigen::MatrixXd central_difference_jacobian_z(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params, const Eigen::VectorXd& z,
                                             double step = kCentralDifferenceStepZ) {
  const auto m = static_cast<Eigen::Index>(problem.residual_count());
  Eigen::MatrixXd j(m, static_cast<Eigen::Index>(params.size()));
  for (Eigen::Index i = 0; i < j.cols(); ++i) {
    Eigen::VectorXd plus = z, minus = z;
    plus[i] += step;
    minus[i] -= step;
    const auto rp = problem.residuals(values_of(params, plus));
    const auto rm = problem.residuals(values_of(params, minus));
    for (Eigen::Index k = 0; k < m; ++k) j(k, i) = (rp[static_cast<std::size_t>(k)] - rm[static_cast<std::size_t>(k)]) / (2.0 * step);
  }
  return j;
}

// ∂r/∂z: the sensitivities' ∂r/∂p chained through the coordinate (∂p/∂z, bounded_parameter.hpp), or
// central differences in z.
Eigen::MatrixXd jacobian_z(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params, const Eigen::VectorXd& z) {
  if (!problem.has_sensitivities()) return central_difference_jacobian_z(problem, params, z);
  const auto rows = static_cast<Eigen::Index>(problem.residual_count()), cols = static_cast<Eigen::Index>(params.size());
  const std::vector<double> dp = problem.residual_jacobian(values_of(params, z));
  Eigen::MatrixXd j = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(dp.data(), rows, cols);
  for (Eigen::Index i = 0; i < cols; ++i) j.col(i) *= params[static_cast<std::size_t>(i)].dvalue_dz(z[i]);
  return j;
}

std::vector<double> row_major(const Eigen::MatrixXd& j) {
  std::vector<double> out;
  for (Eigen::Index r = 0; r < j.rows(); ++r) {
    for (Eigen::Index c = 0; c < j.cols(); ++c) out.push_back(j(r, c));
  }
  return out;
}

Eigen::VectorXd z_of(const std::vector<BoundedParameter>& params, const std::vector<double>& values) {
  Eigen::VectorXd z(static_cast<Eigen::Index>(params.size()));
  for (std::size_t i = 0; i < params.size(); ++i) z[static_cast<Eigen::Index>(i)] = params[i].to_z(values[i]);
  return z;
}

Eigen::MatrixXd to_value_units(const std::vector<BoundedParameter>& params, const Eigen::VectorXd& z, Eigen::MatrixXd j) {
  for (Eigen::Index i = 0; i < j.cols(); ++i) j.col(i) /= params[static_cast<std::size_t>(i)].dvalue_dz(z[i]);
  return j;
}

// Eigen's functor interface: residuals and their Jacobian in z. A simulation that fails (a drawn start
// the integrator cannot follow) ends that start, reported, instead of the whole fit.
struct LmFunctor : Eigen::DenseFunctor<double> {
  LmFunctor(OutputErrorProblem& p, const std::vector<BoundedParameter>& b)
      : Eigen::DenseFunctor<double>(static_cast<int>(b.size()), static_cast<int>(p.residual_count())), problem(p), params(b) {}
  int operator()(const InputType& z, ValueType& f) {
    try {
      const auto r = problem.residuals(values_of(params, z));
      f = Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
      return 0;
    } catch (const std::exception& e) {
      failure = e.what();
      return -1;
    }
  }
  int df(const InputType& z, JacobianType& j) {
    try {
      j = jacobian_z(problem, params, z);
      return 0;
    } catch (const std::exception& e) {
      failure = e.what();
      return -1;
    }
  }
  OutputErrorProblem& problem;
  const std::vector<BoundedParameter>& params;
  std::string failure;
};

double half_sum_squares(const std::vector<double>& r) {
  double s = 0.0;
  for (double x : r) s += x * x;
  return 0.5 * s;
}

}  // namespace

std::vector<double> residual_jacobian(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params,
                                      const std::vector<double>& values) {
  const Eigen::VectorXd z = z_of(params, values);
  return row_major(to_value_units(params, z, jacobian_z(problem, params, z)));
}

std::vector<double> central_difference_jacobian(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params,
                                                const std::vector<double>& values, double step_z) {
  const Eigen::VectorXd z = z_of(params, values);
  return row_major(to_value_units(params, z, central_difference_jacobian_z(problem, params, z, step_z)));
}

const char* gradient_name(const OutputErrorProblem& problem) { return problem.has_sensitivities() ? "sensitivity" : "central-difference"; }

std::vector<std::string> unidentifiable_parameters(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params,
                                                   const std::vector<double>& values) {
  const Eigen::VectorXd z = z_of(params, values);
  // In z a column is the output's change per relative change of the parameter: comparable across them.
  Eigen::MatrixXd j = jacobian_z(problem, params, z);
  const double floor = 1e-6 * std::sqrt(static_cast<double>(j.rows()));
  std::vector<std::string> out;
  std::vector<Eigen::Index> live;
  for (Eigen::Index i = 0; i < j.cols(); ++i) {
    if (j.col(i).norm() < floor) {
      out.push_back(params[static_cast<std::size_t>(i)].name);
    } else {
      live.push_back(i);
    }
  }
  if (live.size() >= 2) {
    Eigen::MatrixXd normalised(j.rows(), static_cast<Eigen::Index>(live.size()));
    for (std::size_t c = 0; c < live.size(); ++c) normalised.col(static_cast<Eigen::Index>(c)) = j.col(live[c]) / j.col(live[c]).norm();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(normalised, Eigen::ComputeThinV);
    const Eigen::VectorXd& s = svd.singularValues();
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      if (s[k] > 1e-5 * s[0]) continue;
      for (std::size_t c = 0; c < live.size(); ++c) {
        const std::string& name = params[static_cast<std::size_t>(live[c])].name;
        if (std::abs(svd.matrixV()(static_cast<Eigen::Index>(c), k)) > 0.3 && std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
      }
    }
  }
  return out;
}

FitResult fit_output_error(OutputErrorProblem& problem, const std::vector<BoundedParameter>& params, const FitSettings& settings) {
  const auto n = static_cast<Eigen::Index>(params.size());
  Eigen::VectorXd z0(n);
  for (Eigen::Index i = 0; i < n; ++i) z0[i] = params[static_cast<std::size_t>(i)].to_z(params[static_cast<std::size_t>(i)].start);
  RandomSource rng(settings.seed);
  FitResult result;
  result.params = params;
  result.gradient = gradient_name(problem);
  Eigen::VectorXd best_z = z0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int s = 0; s < std::max(1, settings.starts); ++s) {
    Eigen::VectorXd z = z0;
    if (s > 0) {
      for (Eigen::Index i = 0; i < n; ++i) z[i] += settings.start_spread * rng.normal();
    }
    StartOutcome outcome;
    outcome.start = values_of(params, z);
    LmFunctor functor(problem, params);
    Eigen::LevenbergMarquardt<LmFunctor> lm(functor);
    lm.setMaxfev(settings.max_iterations * 4);
    // The trust region is measured in z itself (unit scaling, not MINPACK's Jacobian column norms) and
    // starts small (MINPACK's factor is 100): in the log coordinate z a step of 1 is a factor e, and the
    // default first step took a start onto a plateau (thrust ×400, the pendulum pinned on its stopper)
    // that no later step left. Δ0 = factor·‖z‖, about 0.3 here.
    lm.setExternalScaling(true);
    lm.diag().setOnes(n);
    lm.setFactor(0.05);
    lm.setXtol(1e-10);
    lm.setFtol(1e-12);
    const auto status = lm.minimize(z);
    outcome.iterations = static_cast<int>(lm.iterations());
    outcome.value = values_of(params, z);
    if (!functor.failure.empty()) {
      outcome.status = "simulation failed: " + functor.failure;
      outcome.cost = std::numeric_limits<double>::infinity();
    } else {
      outcome.status = status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation ? "iteration limit" : "converged";
      outcome.cost = half_sum_squares(problem.residuals(outcome.value));
    }
    if (outcome.cost < best_cost) {
      best_cost = outcome.cost;
      best_z = z;
      result.best_start = static_cast<std::size_t>(s);
      result.iterations = outcome.iterations;
    }
    result.starts.push_back(std::move(outcome));
  }
  if (!std::isfinite(best_cost)) {
    throw ConfigError("identify: every start failed; the first: " + result.starts.front().status);
  }
  result.value = values_of(params, best_z);
  result.cost = best_cost;
  const double m = static_cast<double>(problem.residual_count());
  result.residual_sd = std::sqrt(2.0 * best_cost / std::max(1.0, m - static_cast<double>(n)));
  const Eigen::MatrixXd j = to_value_units(params, best_z, jacobian_z(problem, params, best_z));
  const Eigen::MatrixXd info = j.transpose() * j;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(info);
  result.std_error.assign(params.size(), std::numeric_limits<double>::quiet_NaN());
  result.correlation.assign(params.size(), std::vector<double>(params.size(), std::numeric_limits<double>::quiet_NaN()));
  if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = result.residual_sd * result.residual_sd * lu.inverse();
    for (Eigen::Index a = 0; a < n; ++a) {
      result.std_error[static_cast<std::size_t>(a)] = std::sqrt(cov(a, a));
      for (Eigen::Index b = 0; b < n; ++b) {
        result.correlation[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
      }
    }
  }
  return result;
}

}  // namespace hilbench
