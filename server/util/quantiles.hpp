#pragma once
#include <cstdint>
#include <vector>

namespace hilbench {

// Order statistics of a sample, for timing reports (nearest-rank quantiles).
struct Quantiles {
  std::uint64_t count = 0;
  double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

[[nodiscard]] Quantiles summarize(std::vector<double> values);

}  // namespace hilbench
