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
  const PlantModel& model = plant_->model();
  nlohmann::json telemetry = nlohmann::json::array();
  for (const auto& f : engine_->telemetry_layout().fields()) telemetry.push_back({{"name", f.name}, {"unit", f.unit}});
  nlohmann::json board = nlohmann::json::array();
  for (const auto& in : engine_->firmware().board_inputs()) {
    board.push_back({{"name", in.name}, {"unit", in.unit}, {"min", in.min}, {"max", in.max}, {"meaning", in.meaning}});
  }
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& k : fault_catalogue()) {
    nlohmann::json parameters = nlohmann::json::array();
    for (const auto& p : k.parameters) {
      parameters.push_back({{"key", p.key}, {"min", p.min}, {"max", p.max}, {"default", p.fallback}, {"is_spec", p.is_spec}, {"meaning", p.meaning}});
    }
    faults.push_back({{"name", k.name}, {"layer", k.layer}, {"meaning", k.meaning}, {"parameters", parameters}});
  }
  return {{"mode", "serve"},
          {"plant", plant_name_},
          {"protocol", protocol_.name},
          {"clock", options_.clock == ClockMode::lockstep ? "lockstep" : "real"},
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
  if (options_.clock == ClockMode::real) {
    const double target = to_seconds(now_ns()) - kFrameLagS;
    if (target > plant_->time()) plant_->advance_to(target);
  }
  const PlantModel& model = plant_->model();
  nlohmann::json frame = {{"t_s", plant_->time()},
                          {"states", named(model.state_specs(), plant_->state())},
                          {"inputs", named(model.input_specs(), plant_->inputs())},
                          {"disturbances", named(model.disturbance_specs(), plant_->disturbances())},
                          {"outputs", named(model.output_specs(), plant_->outputs())},
                          {"held", plant_->held()},
                          {"booted", engine_->booted()},
                          {"firmware", engine_->firmware().state_json()},
                          {"faults_active", faults_.to_json()}};
  if (!engine_->last_telemetry().empty()) {
    PacketBuffer telemetry(engine_->telemetry_layout());
    telemetry.assign(engine_->last_telemetry());
    frame["telemetry"] = telemetry.to_json();
  }
  // The counters a class watches, read without the release thread's lock (no lateness quantiles here).
  const McuCounters& c = engine_->counters();
  frame["counters"] = {{"packets_sent", packets_sent_.load()},
                       {"commands", c.commands},
                       {"nonfinite_commands", c.nonfinite_commands},
                       {"resets", c.resets},
                       {"rx_dropped_overflow", c.rx_dropped_overflow},
                       {"rx_discarded_boot", c.rx_discarded_boot},
                       {"rx_discarded_reset", c.rx_discarded_reset},
                       {"framing_suspect", c.framing_suspect},
                       {"wire_dropped", wire_dropped_},
                       {"wire_corrupted", wire_corrupted_},
                       {"tx_refused_by_host", tx_refused_.load() + (scheduler_ ? scheduler_->bytes_refused() : 0)},
                       {"baud_garbled_bytes", baud_garbled_bytes_}};
  return frame;
}

}  // namespace hilbench
