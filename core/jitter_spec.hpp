#pragma once
// A timing distribution from the command line, in microseconds:
//   fixed[:VALUE]              always VALUE (or the nominal value the option modifies)
//   uniform:LO:HI              uniform in [LO, HI]
//   normal:MEAN:SD[:LO:HI]     normal, optionally truncated (redrawn) to [LO, HI]
#include <string>

#include "core/random_source.hpp"

namespace hilbench {

class JitterSpec {
 public:
  enum class Kind { fixed, uniform, normal };
  static JitterSpec fixed(double value_us);
  static JitterSpec uniform(double lo_us, double hi_us);
  // Throws ConfigError naming `what` (e.g. "--i2c-jitter") on a malformed spec.
  static JitterSpec parse(const std::string& text, double nominal_us, const std::string& what);

  [[nodiscard]] double draw_us(RandomSource& rng) const;
  [[nodiscard]] double mean_us() const;
  [[nodiscard]] std::string describe() const;
  [[nodiscard]] Kind kind() const { return kind_; }

 private:
  Kind kind_ = Kind::fixed;
  double a_ = 0.0, b_ = 0.0;  // fixed: a; uniform: [a, b]; normal: mean a, sd b
  double lo_ = -1e300, hi_ = 1e300;
};

}  // namespace hilbench
