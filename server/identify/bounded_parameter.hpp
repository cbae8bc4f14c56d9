#pragma once
// A fitted parameter and the unbounded coordinate z the optimiser moves it in (Levenberg–Marquardt has
// no bounds): p = lo + exp(z) with only a lower bound (the common case, a positive coefficient: steps are
// relative, so parameters of very different sizes are equally well scaled), a logistic between two
// bounds, p = z·scale with none. A start on a bound is moved just inside it, said in the report.
#include <cstddef>
#include <string>

namespace hilbench {

struct BoundedParameter {
  std::string name;
  std::size_t index = 0;  // in the model's schema
  double lo = 0.0, hi = 0.0;
  double start = 0.0;
  double scale = 1.0;     // |start| or 1: the unbounded case's unit

  [[nodiscard]] double to_value(double z) const;
  [[nodiscard]] double to_z(double value) const;
  [[nodiscard]] double dvalue_dz(double z) const;
};

}  // namespace hilbench
