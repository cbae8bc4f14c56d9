#pragma once
// Implements PlantModel::derivatives and ::jacobian from one templated right-hand side, so a model writes
// its equations once and gets an exact Jacobian from Eigen's forward-mode automatic differentiation
// (no hand-derived partials to drift out of sync, no finite-difference noise for CVODE's Newton solver).
//
// Derived must provide:  template <class S> void rhs(const EvalContext&, const S* x, S* xdot) const;
#include <cassert>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "plant_model.hpp"

namespace hilbench {

inline constexpr int kMaxAutodiffStates = 12;
using AutoDiffDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxAutodiffStates, 1>;
using AutoDiff = Eigen::AutoDiffScalar<AutoDiffDerivatives>;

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

}  // namespace hilbench
