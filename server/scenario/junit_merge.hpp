#pragma once
// One JUnit report from many (the shards of a suite, each runner's junit.xml): every <testsuite> of the
// inputs under one <testsuites> whose tests, failures, errors, skipped and time are their sums.
#include <filesystem>
#include <string>
#include <vector>

namespace hilbench::scenario {

struct JunitTotals {
  std::size_t files = 0, suites = 0, tests = 0, failures = 0, errors = 0, skipped = 0;
  double time_s = 0;
};

// ConfigError naming the file for an input that is missing, not XML, or has no <testsuites>/<testsuite>
// root; nothing is written then.
JunitTotals merge_junit(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs);

}  // namespace hilbench::scenario
