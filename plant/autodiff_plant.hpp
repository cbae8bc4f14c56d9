#pragma once
// Implements PlantModel::derivatives and ::jacobian from one templated right-hand side, so a model writes
// its equations once and gets an exact Jacobian from Eigen's forward-mode automatic differentiation
// (no hand-derived partials to drift out of sync, no finite-difference noise for CVODE's Newton solver).
//
// Derived must provide:  template <class S> void rhs(const EvalContext&, const S* x, S* xdot) const;
//
// AutoDiffSensitivity<Derived, K> adds the parameters as seeds too (parameter_sensitivity.hpp): a model
// whose equations read their parameters through a coefficient struct K<T> templated on the scalar gets
// f_x s + f_p from the very equations it simulates with. Derived provides
//   template <class T, class Value> K<T> coefficients_of(Value value) const;   // value(index) -> T
//   template <class S, class T> void rhs_with(const K<T>&, const EvalContext&, const S* x, S* xdot) const;
//   template <class S, class T> S guard_with(const K<T>&, std::size_t guard, const EvalContext&, const S* x) const;
// and ParameterSensitivity's differentiable() and jump_tangent().
#include <array>
#include <cassert>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "parameter_sensitivity.hpp"
#include "plant_model.hpp"

namespace hilbench {

inline constexpr int kMaxAutodiffStates = 12;
using AutoDiffDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxAutodiffStates, 1>;
using AutoDiff = Eigen::AutoDiffScalar<AutoDiffDerivatives>;

// Directions of a sensitivity evaluation: one per fitted parameter, plus one (the flow) at an event. The
// derivative vectors have a fixed size (8, or 16 for more than 8 parameters): a dynamic-size vector's
// copies (memmove calls) took a third of a sensitivity run's time, and a fixed vector's operations are
// straight-line SIMD code; the unused directions stay zero.
inline constexpr int kMaxSensitivityDirections = 16;
template <int N>
using FixedSensitivityScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;
using NarrowSensitivityScalar = FixedSensitivityScalar<8>;
using SensitivityScalar = FixedSensitivityScalar<kMaxSensitivityDirections>;

// Whether a coefficient is exactly `value` with no derivative: a model skips a term that is off (a zero
// coefficient) or takes a cheaper exact form (an exponent of 2); a seeded coefficient, even at that value,
// has a derivative, so the general form stays.
inline bool is_exactly(double v, double value) { return v == value; }
template <class Der>
bool is_exactly(const Eigen::AutoDiffScalar<Der>& v, double value) {
  return v.value() == value && v.derivatives().isZero(0.0);
}
template <class T>
bool is_inactive(const T& v) {
  return is_exactly(v, 0.0);
}

template <class Derived>
class AutoDiffPlant : public PlantModel {
 public:
  void derivatives(const EvalContext& ctx, std::span<const double> x, std::span<double> xdot) const final {
    self().template rhs<double>(ctx, x.data(), xdot.data());
  }

  void jacobian(const EvalContext& ctx, std::span<const double> x, std::span<double> jac) const final {
    const int n = static_cast<int>(x.size());
    assert(n <= kMaxAutodiffStates);
    AutoDiff xa[kMaxAutodiffStates];
    AutoDiff fa[kMaxAutodiffStates];
    for (int i = 0; i < n; ++i) {
      xa[i] = AutoDiff(x[static_cast<std::size_t>(i)], n, i);
    }
    self().template rhs<AutoDiff>(ctx, xa, fa);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const auto& der = fa[r].derivatives();
        jac[static_cast<std::size_t>(r * n + c)] = der.size() > c ? der[c] : 0.0;
      }
    }
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

// K: Derived's coefficient struct template.
template <class Derived, template <class> class K>
class AutoDiffSensitivity : public ParameterSensitivity {
 public:
  void seed_parameters(std::span<const std::size_t> params) final {
    const std::size_t np = params.size();
    assert(np < static_cast<std::size_t>(kMaxSensitivityDirections));
    identity_.assign(np * np, 0.0);
    for (std::size_t j = 0; j < np; ++j) identity_[j * np + j] = 1.0;
    seeded_params_ = np;
    narrow_.reset();
    wide_.reset();
    if (np <= 8) {
      narrow_.emplace(self().template coefficients_of<NarrowSensitivityScalar>(parameter_values<NarrowSensitivityScalar>(params, identity_, np)));
    } else {
      wide_.emplace(self().template coefficients_of<SensitivityScalar>(parameter_values<SensitivityScalar>(params, identity_, np)));
    }
  }

  void sensitivity_rhs(const EvalContext& ctx, std::span<const double> x, std::span<const double> s, std::span<double> xdot,
                       std::span<double> sdot) const final {
    if (narrow_) {
      rhs_along(*narrow_, ctx, x, s, xdot, sdot);
    } else {
      assert(wide_);
      rhs_along(*wide_, ctx, x, s, xdot, sdot);
    }
  }

  void guard_directional(std::size_t guard, const EvalContext& ctx, std::span<const double> x, std::span<const double> dx,
                         std::span<const std::size_t> params, std::span<const double> dp, std::size_t m, std::span<double> out) const final {
    assert(x.size() <= kMaxAutodiffStates && m <= static_cast<std::size_t>(kMaxSensitivityDirections));
    std::array<SensitivityScalar, kMaxAutodiffStates> xs;
    seed_states(x, dx, m, xs);
    const K<SensitivityScalar> k = self().template coefficients_of<SensitivityScalar>(parameter_values<SensitivityScalar>(params, dp, m));
    read(self().template guard_with<SensitivityScalar>(k, guard, ctx, xs.data()), m, out);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  template <class A>
  void rhs_along(const K<A>& k, const EvalContext& ctx, std::span<const double> x, std::span<const double> s, std::span<double> xdot,
                 std::span<double> sdot) const {
    const std::size_t n = x.size(), m = seeded_params_;
    assert(n <= kMaxAutodiffStates);
    std::array<A, kMaxAutodiffStates> xs, fs;
    seed_states(x, s, m, xs);
    self().template rhs_with<A>(k, ctx, xs.data(), fs.data());
    for (std::size_t i = 0; i < n; ++i) {
      xdot[i] = fs[i].value();
      read(fs[i], m, sdot.subspan(i * m, m));
    }
  }

  // Row i of dx (m wide) as x_i's derivatives, the rest of the fixed vector zero.
  template <class A>
  static void seed_states(std::span<const double> x, std::span<const double> dx, std::size_t m, std::array<A, kMaxAutodiffStates>& xs) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      xs[i].value() = x[i];
      xs[i].derivatives().setZero();
      for (std::size_t j = 0; j < m; ++j) xs[i].derivatives()[static_cast<Eigen::Index>(j)] = dx[i * m + j];
    }
  }
  // Every parameter as a scalar: the ones in `params` moving along their rows of dp, the rest constant.
  template <class A>
  auto parameter_values(std::span<const std::size_t> params, std::span<const double> dp, std::size_t m) const {
    return [this, params, dp, m](std::size_t index) {
      A v(self().parameters()[index]);  // derivatives zero
      for (std::size_t j = 0; j < params.size(); ++j) {
        if (params[j] != index) continue;
        for (std::size_t d = 0; d < m; ++d) v.derivatives()[static_cast<Eigen::Index>(d)] = dp[j * m + d];
      }
      return v;
    };
  }
  template <class A>
  static void read(const A& v, std::size_t m, std::span<double> out) {
    for (std::size_t j = 0; j < m; ++j) out[j] = v.derivatives()[static_cast<Eigen::Index>(j)];
  }

  // The coefficients with each seeded parameter along its own direction (seed_parameters()).
  std::optional<K<NarrowSensitivityScalar>> narrow_;
  std::optional<K<SensitivityScalar>> wide_;
  std::size_t seeded_params_ = 0;
  std::vector<double> identity_;
};

}  // namespace hilbench
