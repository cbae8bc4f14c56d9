// The serve session's side of the web dashboard: its description and its state frames. Actions from
// the page are control requests (ServeSession::control through the shared dispatcher), not here.
#include <cmath>

#include "faults/fault_set.hpp"
#include "mcu/device_firmware.hpp"
#include "serve_session.hpp"

namespace hilbench {

namespace {
// The plant may not be advanced past instants the engine can still act at: a command's arrival is
// dated one OS delivery latency before we read it. A frame 5 ms behind the wall clock is invisible on a
// 60 Hz page and never gets ahead of the engine.
constexpr double kFrameLagS = 0.005;

nlohmann::json signal_list(std::span<const SignalSpec> specs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : specs) out.push_back({{"name", s.name}, {"unit", s.unit}, {"meaning", s.meaning}});
  return out;
}

nlohmann::json named(std::span<const SignalSpec> specs, std::span<const double> values) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < specs.size() && i < values.size(); ++i) {
    out[specs[i].name] = std::isfinite(values[i]) ? nlohmann::json(values[i]) : nlohmann::json(nullptr);
  }
  return out;
}
}  // namespace

nlohmann::json ServeSession::dashboard_info() {
  std::lock_guard lock(mutex_);
  const PlantModel& model = device_->plant().model();
  const McuEngine& engine = device_->engine();
  nlohmann::json telemetry = nlohmann::json::array();
  for (const auto& f : engine.telemetry_layout().fields()) telemetry.push_back({{"name", f.name}, {"unit", f.unit}});
  nlohmann::json board = nlohmann::json::array();
  for (const auto& in : engine.firmware().board_inputs()) {
    board.push_back({{"name", in.name}, {"unit", in.unit}, {"min", in.min}, {"max", in.max}, {"meaning", in.meaning}});
  }
  // The faults this device has (its firmware's and the wire's), as the page offers them.
  nlohmann::json faults = nlohmann::json::array();
  for (const Fault id : device_->faults().supported()) {
    const FaultKind& k = fault_kind(id);
    nlohmann::json parameters = nlohmann::json::array();
    for (const auto& p : k.parameters) {
      parameters.push_back({{"key", p.key}, {"min", p.min}, {"max", p.max}, {"default", p.fallback}, {"is_spec", p.is_spec}, {"meaning", p.meaning}});
    }
    faults.push_back({{"name", k.name}, {"layer", k.layer}, {"meaning", k.meaning}, {"parameters", parameters}});
  }
  return {{"mode", "serve"},
          {"plant", device_->plant_name()},
          {"protocol", device_->protocol().name},
          {"device", device_->describe()},
          {"clock", clock_->lockstep() ? "lockstep" : "real"},
          {"states", signal_list(model.state_specs())},
          {"inputs", signal_list(model.input_specs())},
          {"outputs", signal_list(model.output_specs())},
          {"disturbances", signal_list(model.disturbance_specs())},
          {"telemetry", telemetry},
          {"board_inputs", board},
          {"tap", model.tap_target().has_value()},
          {"faults", faults},
          {"controls", true}};
}

nlohmann::json ServeSession::dashboard_frame() {
  std::lock_guard lock(mutex_);
  PlantSimulator& plant = device_->plant();
  const McuEngine& engine = device_->engine();
  if (clock_->plant_follows_wall()) {
    const double target = to_seconds(now_ns()) - kFrameLagS;
    if (target > plant.time()) plant.advance_to(target);
  }
  const PlantModel& model = plant.model();
  nlohmann::json frame = {{"t_s", plant.time()},
                          {"states", named(model.state_specs(), plant.state())},
                          {"inputs", named(model.input_specs(), plant.inputs())},
                          {"disturbances", named(model.disturbance_specs(), plant.disturbances())},
                          {"outputs", named(model.output_specs(), plant.outputs())},
                          {"held", plant.held()},
                          {"booted", engine.booted()},
                          {"firmware", engine.firmware().state_json()},
                          {"faults_active", device_->faults().to_json()}};
  if (!engine.last_telemetry().empty()) {
    PacketBuffer telemetry(engine.telemetry_layout());
    telemetry.assign(engine.last_telemetry());
    frame["telemetry"] = telemetry.to_json();
  }
  // The counters a class watches, read without the release thread's lock (no lateness quantiles here).
  const McuCounters& c = engine.counters();
  frame["counters"] = {{"packets_sent", packets_sent_.load()},
                       {"commands", c.commands},
                       {"nonfinite_commands", c.nonfinite_commands},
                       {"resets", c.resets},
                       {"rx_dropped_overflow", c.rx_dropped_overflow},
                       {"rx_discarded_boot", c.rx_discarded_boot},
                       {"rx_discarded_reset", c.rx_discarded_reset},
                       {"framing_suspect", c.framing_suspect},
                       {"wire_dropped", wire_->dropped()},
                       {"wire_corrupted", wire_->corrupted()},
                       {"tx_refused_by_host", clock_->bytes_refused()},
                       {"baud_garbled_bytes", line_->garbled_bytes()}};
  return frame;
}

}  // namespace hilbench
