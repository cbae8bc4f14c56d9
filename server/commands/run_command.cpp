// hilbench run: one scenario file, judged by its assertions (exit 0 pass, 1 an assertion failed, 2 the
// scenario could not run or the file is bad).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "scenario/junit_writer.hpp"
#include "scenario/run_outputs.hpp"
#include "scenario/scenario_runner.hpp"

namespace hilbench {
namespace {

int run_scenario(const cli::ParsedOptions& options) {
  if (options.positional().size() != 1) throw cli::UsageError("hilbench run: expected one scenario FILE.json");
  const std::filesystem::path file = options.positional()[0];
  scenario::RunOptions run_options;
  if (options.has("seed")) {
    const long long seed = options.get_integer("seed");
    if (seed < 0) throw cli::UsageError("hilbench run: --seed: expected a non-negative integer");
    run_options.seed = static_cast<std::uint64_t>(seed);
  }
  run_options.plot = !options.has("no-plot");
  scenario::Scenario s = scenario::load_scenario(file);  // ConfigError: exit 2 with the message
  const std::filesystem::path out = options.has("out") ? std::filesystem::path(options.get("out")) : std::filesystem::path("runs") / s.name;
  run_options.out_dir = out;
  std::filesystem::create_directories(out);
  scenario::ScenarioRunner runner(std::move(s), run_options);

  scenario::JunitCase junit;
  junit.name = runner.scenario().name;
  junit.file = file.string();
  scenario::RunResult result;
  try {
    result = runner.run();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    std::cerr << "hilbench run: " << file.string() << ": could not run: " << e.what() << "\n";
    if (options.has("junit")) {
      junit.outcome = scenario::JunitCase::Outcome::error;
      junit.message = e.what();
      junit.lines = {e.what()};
      scenario::write_junit(options.get("junit"), "hilbench", {junit});
    }
    return 2;
  }
  scenario::write_run_outputs(runner, result, out, run_options.plot);

  const double factor = result.loop_wall_s > 0 ? result.simulated_s / result.loop_wall_s : 0.0;
  std::printf("scenario %s (%s): %.2f s simulated in %.4f s wall (%.0fx real time), seed %llu\n", result.name.c_str(),
              file.string().c_str(), result.simulated_s, result.loop_wall_s, factor, static_cast<unsigned long long>(result.seed));
  std::size_t failed = 0;
  std::string first_failure;
  for (const auto& a : result.assertions) {
    std::printf("%s\n", a.line.c_str());
    junit.lines.push_back(a.line);
    if (!a.pass) {
      if (failed == 0) first_failure = a.line;
      ++failed;
    }
  }
  std::printf("%s: %zu of %zu assertions %s; outputs in %s%s\n", failed == 0 ? "PASS" : "FAIL",
              failed == 0 ? result.assertions.size() : failed, result.assertions.size(), failed == 0 ? "passed" : "failed",
              out.string().c_str(), result.plot_note.empty() ? "" : (" (no plot: " + result.plot_note + ")").c_str());
  if (options.has("junit")) {
    junit.time_s = result.total_wall_s;
    junit.outcome = failed == 0 ? scenario::JunitCase::Outcome::pass : scenario::JunitCase::Outcome::fail;
    junit.message = first_failure;
    scenario::write_junit(options.get("junit"), "hilbench", {junit});
  }
  return failed == 0 ? 0 : 1;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "run",
    .summary = "run one scenario (plant, controller, events, assertions) in lockstep; exit 0 pass, 1 fail, 2 error",
    .positional = "FILE.json",
    .description =
        "Runs the scenario against the emulated device (the same session as 'hilbench serve', lockstep) with an\n"
        "in-process controller or an external host program on a pty, fires its events through the control\n"
        "handler, evaluates every assertion and prints one line each. Writes DIR/trace.csv (one row per host\n"
        "sample), DIR/result.json (every assertion with its measured value, events, counters) and DIR/plot.png\n"
        "(gnuplot). Exit 0 when every assertion passed, 1 when one failed, 2 when the file is bad or the\n"
        "scenario could not run. See fixtures/scenarios/ and docs/scenarios.md for the format.",
    .options = {{"out", "DIR", "output folder (default runs/NAME)", ""},
                {"junit", "FILE", "also write a JUnit XML file with this scenario as one testcase", ""},
                {"seed", "N", "seed for every random draw (overrides the file's)", ""},
                {"no-plot", "", "do not draw plot.png", ""}},
    .max_positional = 1,
    .run = run_scenario,
});

}  // namespace
}  // namespace hilbench
