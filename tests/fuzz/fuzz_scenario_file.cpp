// Fuzzes scenario files (`hilbench run FILE.json`, `suite`): the input is the file, loaded by
// load_scenario and checked by the ScenarioRunner's constructor as `hilbench run` does before it runs
// anything (plant, controller, measurements, and a dry session that applies the overrides and every event
// through the control handler). The run itself is not started (it spawns hosts and lasts the scenario's
// duration). A clean refusal is a ConfigError naming the file and key; anything else escaping is a finding.
#include <cstdint>

#include "fuzz_support.hpp"
#include "scenario/scenario_file.hpp"
#include "scenario/scenario_runner.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  const auto file = fuzz::Scratch::instance().write("scenario.json", fuzz::text(data, size));
  fuzz::refused_cleanly_or_ran("scenario file", [&] {
    scenario::ScenarioRunner runner(scenario::load_scenario(file), scenario::RunOptions{});
    (void)runner.scenario().name;
  });
  return 0;
}
