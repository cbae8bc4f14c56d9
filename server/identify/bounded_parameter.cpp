#include "bounded_parameter.hpp"

#include <algorithm>
#include <cmath>

namespace hilbench {

double BoundedParameter::to_value(double z) const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  double v = 0.0;
  if (has_lo && has_hi) {
    v = lo + (hi - lo) / (1.0 + std::exp(-z));
  } else if (has_lo) {
    v = lo + std::exp(std::min(z, 700.0));
  } else if (has_hi) {
    v = hi - std::exp(std::min(z, 700.0));
  } else {
    v = z * scale;
  }
  // Rounding at a saturated logistic or exp could land exactly on a bound the schema excludes.
  return std::clamp(v, lo, hi);
}

double BoundedParameter::to_z(double value) const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    const double f = (value - lo) / (hi - lo);
    return std::log(f / (1.0 - f));
  }
  if (has_lo) return std::log(value - lo);
  if (has_hi) return std::log(hi - value);
  return value / scale;
}

double BoundedParameter::dvalue_dz(double z) const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    const double s = 1.0 / (1.0 + std::exp(-z));
    return (hi - lo) * s * (1.0 - s);
  }
  if (has_lo) return std::exp(std::min(z, 700.0));
  if (has_hi) return -std::exp(std::min(z, 700.0));
  return scale;
}

}  // namespace hilbench
