// hilbench junit-merge OUT.xml IN.xml...: the shards' JUnit reports as one (scenario/junit_merge.hpp).
#include <cstdio>

#include "cli/command.hpp"
#include "scenario/junit_merge.hpp"

namespace hilbench {
namespace {

int run_junit_merge(const cli::ParsedOptions& options) {
  const auto& args = options.positional();
  if (args.size() < 2) throw cli::UsageError("hilbench junit-merge: expected OUT.xml and at least one IN.xml");
  std::vector<std::filesystem::path> inputs(args.begin() + 1, args.end());
  const auto t = scenario::merge_junit(args.front(), inputs);
  if (options.has("expect-tests")) {
    // A shard that crashed before writing its report, or ran the wrong share, shows as a count that differs.
    const long long expected = options.get_integer("expect-tests");
    if (expected < 0 || static_cast<std::size_t>(expected) != t.tests) {
      std::fprintf(stderr, "hilbench junit-merge: %zu tests in the reports, expected %lld (a shard missing or run twice?)\n",
                   t.tests, expected);
      return 2;
    }
  }
  std::printf("junit-merge: %zu files, %zu suites, %zu tests, %zu failures, %zu errors, %zu skipped, %.2f s -> %s\n", t.files,
              t.suites, t.tests, t.failures, t.errors, t.skipped, t.time_s, args.front().c_str());
  // The merged report's verdict, as the suite's: 0 only if everything passed.
  return t.failures == 0 && t.errors == 0 ? 0 : 1;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "junit-merge",
    .summary = "merge JUnit reports (a suite's shards) into one; exit 0 only if none failed",
    .positional = "OUT.xml IN.xml...",
    .description =
        "Every <testsuite> of the inputs goes under one <testsuites> whose tests, failures, errors, skipped and\n"
        "time are their sums. An input that is missing, not XML or not JUnit is an error naming it, and\n"
        "nothing is written. Exit 0 when the merged report has no failure and no error, 1 otherwise; 2 with\n"
        "--expect-tests N when the total differs from N.",
    .options = {{"expect-tests", "N", "exit 2 unless the reports hold N tests in all (every shard reported once)", ""}},
    .max_positional = 10000,
    .run = run_junit_merge,
});

}  // namespace
}  // namespace hilbench
