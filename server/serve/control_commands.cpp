#include "control_commands.hpp"

#include <cmath>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "mcu/device_firmware.hpp"

namespace hilbench {

namespace {

// request[key] as a number in [min, max]: "CMD.KEY: 7 is out of range [0, 1]".
double number(const nlohmann::json& request, const std::string& key, double min, double max) {
  const std::string where = request.at("cmd").get<std::string>() + "." + key;
  const auto& v = request.at(key);
  if (!v.is_number()) throw ConfigError(where + ": expected a number, got " + json_type_name(v));
  const double x = v.get<double>();
  if (!(x >= min && x <= max)) {
    throw ConfigError(where + ": " + format_number(x) + " is out of range [" + format_number(min) + ", " + format_number(max) + "]");
  }
  return x;
}

std::string fault_name(const nlohmann::json& request, const std::string& cmd) {
  if (!request.contains("name") || !request.at("name").is_string()) throw ConfigError(cmd + ".name: expected the fault's name (a string)");
  return request.at("name").get<std::string>();
}

nlohmann::json set(const nlohmann::json& request, ControlTarget& target) {
  Device& device = target.device();
  PlantSimulator& plant = device.plant();
  std::vector<std::string> allowed{"cmd", "params", "state"};
  const auto inputs = device.engine().firmware().board_inputs();
  for (const auto& in : inputs) allowed.push_back(in.name);
  reject_unknown_keys(request, allowed, "set");
  // Validate everything before changing anything.
  ParameterSet trial = plant.model().parameters();
  if (request.contains("params")) trial.apply_json(request.at("params"), "set.params", false);
  std::vector<std::pair<std::string, double>> board;
  for (const auto& in : inputs) {
    if (request.contains(in.name)) board.emplace_back(in.name, number(request, in.name, in.min, in.max));
  }
  // The true state by name, e.g. {"alpha_rad": 0.1}: a hand placing the rig somewhere; the rest of the
  // state is kept and the model makes the mode consistent (a stuck joint that was moved slips).
  std::vector<std::pair<std::size_t, double>> state_edits;
  if (request.contains("state")) {
    const nlohmann::json& st = request.at("state");
    if (!st.is_object()) throw ConfigError("set.state: expected an object of state names to values");
    const auto specs = plant.model().state_specs();
    for (const auto& [name, value] : st.items()) {
      const std::size_t i = index_of_signal(specs, name);
      if (i >= specs.size()) {
        throw ConfigError("set.state." + name + ": unknown state (known: " + join(specs, [](const auto& s) { return s.name; }) + ")");
      }
      if (!value.is_number() || !std::isfinite(value.get<double>())) throw ConfigError("set.state." + name + ": expected a finite number");
      state_edits.emplace_back(i, value.get<double>());
    }
  }
  (void)target.plant_now_s();
  if (!state_edits.empty()) {
    std::vector<double> x(plant.state().begin(), plant.state().end());
    for (const auto& [i, v] : state_edits) x[i] = v;
    plant.edit_state(x);
  }
  if (request.contains("params")) {
    plant.model().parameters() = trial;
    plant.parameters_changed();
  }
  for (const auto& [name, value] : board) device.engine().firmware().set_board_input(name, value);
  return {{"applied", request}};
}

nlohmann::json tap(const nlohmann::json& request, ControlTarget& target) {
  PlantSimulator& plant = target.device().plant();
  const auto tapped = plant.model().tap_target();
  if (!tapped) throw ConfigError("tap: this plant cannot be tapped");
  if (request.contains("dtheta") == request.contains("impulse")) throw ConfigError("tap: give exactly one of dtheta (rad/s) or impulse (N m s)");
  const double dv = request.contains("dtheta") ? number(request, "dtheta", -1000, 1000) : number(request, "impulse", -10, 10) / tapped->inertia_kg_m2;
  (void)target.plant_now_s();
  std::vector<double> x(plant.state().begin(), plant.state().end());
  const double before = x[tapped->velocity_state];
  x[tapped->velocity_state] += dv;
  plant.edit_state(x);
  return {{"velocity_before", before}, {"velocity_after", plant.state()[tapped->velocity_state]}};
}

nlohmann::json torque(const nlohmann::json& request, ControlTarget& target) {
  PlantSimulator& plant = target.device().plant();
  if (plant.disturbances().empty()) throw ConfigError("torque: this plant takes no disturbance");
  if (!request.contains("value")) throw ConfigError("torque.value: missing key (N m)");
  const double value = number(request, "value", -100, 100);
  const double for_s = request.contains("for_s") ? number(request, "for_s", 0, 3600) : 0.0;
  (void)target.plant_now_s();
  std::vector<double> d(plant.disturbances().begin(), plant.disturbances().end());
  d[0] = value;
  plant.set_disturbances(d);
  // The torque ends at plant time, so a lockstep run ends it at the same simulated instant every time.
  if (for_s > 0) plant.schedule_disturbances(plant.time() + for_s, std::vector<double>(d.size(), 0.0));
  return {{"torque_nm", value}, {"for_s", for_s}};
}

nlohmann::json hold(const nlohmann::json& request, ControlTarget& target) {
  PlantSimulator& plant = target.device().plant();
  const auto held = plant.model().tap_target();
  if (!held) throw ConfigError("hold: this plant cannot be held");
  if (!request.contains("theta")) throw ConfigError("hold.theta: missing key (rad)");
  const double theta = number(request, "theta", -10, 10);
  (void)target.plant_now_s();
  plant.hold(held->position_state, held->velocity_state, theta);
  return {{"held_at", plant.state()[held->position_state]}};
}

nlohmann::json release(const nlohmann::json&, ControlTarget& target) {
  (void)target.plant_now_s();
  PlantSimulator& plant = target.device().plant();
  const bool was = plant.held();
  plant.release();
  return {{"was_held", was}};
}

nlohmann::json fault(const nlohmann::json& request, ControlTarget& target) {
  const std::string name = fault_name(request, "fault");
  nlohmann::json parameters = request;
  parameters.erase("cmd");
  parameters.erase("name");
  FaultSet& faults = target.device().faults();
  if (name == fault_kind(Fault::garbage).name) {
    // A one-time burst: validated like any fault of this device, then injected once, never active.
    const ActiveFault burst = faults.validate(name, parameters);
    target.inject_garbage(static_cast<std::size_t>(burst.number("bytes")));
    return {{"injected", burst.number("bytes")}};
  }
  (void)target.plant_now_s();
  faults.activate(name, parameters);
  return {{"faults_active", faults.to_json()}};
}

nlohmann::json clear(const nlohmann::json& request, ControlTarget& target) {
  FaultSet& faults = target.device().faults();
  const bool was = faults.clear(fault_name(request, "clear"));
  return {{"was_active", was}, {"faults_active", faults.to_json()}};
}

}  // namespace

const std::vector<ControlCommand>& control_commands() {
  static const std::vector<ControlCommand> table{
      {"state", std::vector<std::string>{}, "the true plant state, the MCU's and the counters",
       [](const nlohmann::json&, ControlTarget& t) { return t.state(); }},
      {"set", std::nullopt, "parameters, true state (a hand placing the rig) and board inputs (the knob)", set},
      {"tap", std::vector<std::string>{"dtheta", "impulse"}, "a tap: a velocity step (rad/s) or an impulse (N m s)", tap},
      {"torque", std::vector<std::string>{"value", "for_s"}, "an external torque, for a while or until changed", torque},
      {"hold", std::vector<std::string>{"theta"}, "a hand holding the pendulum at an angle", hold},
      {"release", std::vector<std::string>{}, "the hand lets go", release},
      {"reset", std::vector<std::string>{}, "the MCU's reset line (bytes not yet on the wire are lost)",
       [](const nlohmann::json&, ControlTarget& t) -> nlohmann::json { return {{"reset_at_s", to_seconds(t.reset_mcu())}}; }},
      {"fault", std::nullopt, "a fault by name with its parameters (garbage: a one-time burst)", fault},
      {"clear", std::vector<std::string>{"name"}, "an active fault ends", clear},
      {"reset_timing", std::vector<std::string>{}, "the timing statistics (last-byte lateness) start again from now",
       [](const nlohmann::json&, ControlTarget& t) -> nlohmann::json {
         t.reset_timing();
         return nlohmann::json::object();
       }},
  };
  return table;
}

nlohmann::json run_control_command(const nlohmann::json& request, ControlTarget& target) {
  const auto cmd_it = request.find("cmd");
  if (cmd_it == request.end()) throw ConfigError("missing key 'cmd'");
  if (!cmd_it->is_string()) throw ConfigError("cmd: expected a string, got " + json_type_name(*cmd_it));
  const std::string cmd = cmd_it->get<std::string>();
  for (const ControlCommand& c : control_commands()) {
    if (c.name != cmd) continue;
    if (c.keys) {
      std::vector<std::string> allowed{"cmd"};
      allowed.insert(allowed.end(), c.keys->begin(), c.keys->end());
      reject_unknown_keys(request, allowed, cmd);
    }
    return c.handle(request, target);
  }
  throw ConfigError("unknown cmd '" + cmd + "' (known: " + join(control_commands(), [](const ControlCommand& c) { return c.name; }) + ")");
}

}  // namespace hilbench
