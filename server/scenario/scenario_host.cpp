#include "scenario_host.hpp"

#include "core/config_error.hpp"

namespace hilbench::scenario {

std::unique_ptr<ScenarioHost> make_scenario_host(const Scenario& scenario, const ProtocolSpec& protocol) {
  if (scenario.controller_type == "listen") return make_listening_host(scenario, protocol);
  if (protocol.command.fields().empty()) {
    throw ConfigError(scenario.file.string() + ": plant: protocol '" + protocol.name +
                      "' takes no commands: its device runs its own loop; listen to it with \"controller\": {\"type\": \"listen\"}");
  }
  if (scenario.controller_type == "command") return make_external_host(scenario, protocol);
  return make_in_process_host(scenario, protocol);
}

}  // namespace hilbench::scenario
