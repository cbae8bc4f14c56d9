#include "scenario_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::scenario {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string relabel(const std::string& where, const std::exception& e) { return where + ": " + e.what(); }

}  // namespace

nlohmann::json RunResult::to_json() const {
  nlohmann::json a = nlohmann::json::array();
  return {{"name", name},
          {"file", file.string()},
          {"status", pass ? "pass" : "fail"},
          {"seed", seed},
          {"simulated_s", simulated_s},
          {"loop_wall_s", loop_wall_s},
          {"total_wall_s", total_wall_s},
          {"realtime_factor", loop_wall_s > 0 ? simulated_s / loop_wall_s : 0.0},
          {"assertions", [&] {
             for (const auto& r : assertions) a.push_back(r.to_json());
             return a;
           }()},
          {"events", events},
          {"counters", counters},
          {"plot", plot_note.empty() ? nlohmann::json("plot.png") : nlohmann::json(plot_note)}};
}

ScenarioRunner::ScenarioRunner(Scenario scenario, RunOptions options)
    : scenario_(std::move(scenario)), options_(std::move(options)), seed_(options_.seed.value_or(scenario_.seed)) {
  const std::string file = scenario_.file.string();
  if (scenario_.clock == ClockMode::real) {
    throw ConfigError(file + ": clock: 'real' is not supported by scenarios yet (lockstep only; serve a real-clock host with 'hilbench serve')");
  }
  try {
    DeviceSpec device = load_device_spec(scenario_.plant);
    nominal_ = std::move(device.plant);
    protocol_ = std::move(device.protocol);
  } catch (const ConfigError& e) {
    throw ConfigError(relabel(file + ": plant", e));
  }
  host_ = make_scenario_host(scenario_, protocol_);

  // A dry session: the overrides and every event go through the control handler in order, so a bad
  // request fails now, with the live handler's own message, instead of halfway through the run.
  nlohmann::json stats;
  {
    boost::asio::io_context dry_io;
    auto line = std::make_unique<MemoryTransport>();
    MemoryTransport* host = line.get();
    ServeSession dry(dry_io, serve_options(), std::move(line));
    (void)dry.start();
    if (scenario_.overrides.contains("params")) {
      try {
        (void)dry.control({{"cmd", "set"}, {"params", scenario_.overrides.at("params")}});
      } catch (const ConfigError& e) {
        throw ConfigError(relabel(file + ": overrides", e));
      }
    }
    host->host_open(0);
    for (const Event& e : scenario_.events) {
      try {
        (void)dry.control(e.request);
      } catch (const ConfigError& x) {
        throw ConfigError(relabel(e.where + "." + e.kind, x));
      }
    }
    stats = dry.stats_json();
  }
  build_catalog(stats);
  check_signals();
}

ScenarioRunner::~ScenarioRunner() = default;

ServeSession& ScenarioRunner::start_session(ServeOptions options, std::unique_ptr<SerialTransport> transport) {
  // The run's packet record, beside its trace: enough to rerun it anywhere (`hilbench rerun`).
  if (!options_.out_dir.empty()) {
    std::filesystem::create_directories(options_.out_dir);
    options.record = (options_.out_dir / "record.csv").string();
  }
  session_ = std::make_unique<ServeSession>(io_, options, std::move(transport));
  apply_state(scenario_.boot_state);  // before the MCU boots (and zeroes or calibrates its sensors)
  (void)session_->start();
  if (scenario_.overrides.contains("params")) (void)session_->control({{"cmd", "set"}, {"params", scenario_.overrides.at("params")}});
  return *session_;
}

void ScenarioRunner::begin_at_zero() {
  plant_t0_ = session_->plant().time();
  apply_state(scenario_.initial);
}

ServeOptions ScenarioRunner::serve_options() const {
  ServeOptions o;
  o.plant = scenario_.plant;
  o.clock = ClockMode::lockstep;
  o.ts_s = scenario_.period_s;
  o.device.seed = seed_;
  o.device.boot_ms = scenario_.boot_ms;
  o.realtime = false;
  if (scenario_.overrides.contains("integrator")) o.device.integrator = scenario_.overrides.at("integrator");
  return o;
}

void ScenarioRunner::build_catalog(const nlohmann::json& stats) {
  const PlantModel& model = *nominal_.model;
  col_plant_t_ = trace_.add_column("plant_t_s", "s");
  catalog_.add_column("plant_t_s", col_plant_t_, "s");
  const auto add_group = [&](std::span<const SignalSpec> specs) {
    std::size_t first = trace_.columns().size();
    for (const auto& s : specs) {
      const std::size_t c = trace_.add_column(s.name, s.unit);
      catalog_.add_column(s.name, c, s.unit);
    }
    return first;
  };
  col_state_ = add_group(model.state_specs());
  col_input_ = add_group(model.input_specs());
  col_dist_ = add_group(model.disturbance_specs());
  col_output_ = trace_.columns().size();
  for (const auto& s : model.output_specs()) {
    if (catalog_.has(s.name)) continue;  // an output that is a state (the furuta encoders' shaft angles)
    output_columns_.push_back(&s - model.output_specs().data());
    catalog_.add_column(s.name, trace_.add_column(s.name, s.unit), s.unit);
  }
  // One command field: "command" (also "command.NAME"); several: "command.NAME" each.
  col_command_ = trace_.columns().size();
  for (const auto& f : protocol_.command.fields()) {
    const std::string name = protocol_.command.fields().size() == 1 ? std::string("command") : "command." + f.name;
    const std::size_t c = trace_.add_column(name, f.unit);
    catalog_.add_column(name, c, f.unit);
    if (protocol_.command.fields().size() == 1) catalog_.add_alias("command." + f.name, catalog_.resolve("command", ""));
  }
  col_telemetry_ = trace_.columns().size();
  std::vector<std::pair<std::string, std::string>> telemetry_fields;  // packet fields, or the text line's
  for (const auto& f : protocol_.telemetry.fields()) telemetry_fields.emplace_back(f.name, f.unit);
  if (protocol_.telemetry_line) {
    for (const auto& f : protocol_.telemetry_line->fields()) telemetry_fields.emplace_back(f.name, f.unit);
  }
  for (const auto& [name, unit] : telemetry_fields) catalog_.add_column("telemetry." + name, trace_.add_column("telemetry." + name, unit), unit);
  for (const auto& [name, unit] : telemetry_fields) {
    if (!catalog_.has(name)) catalog_.add_alias(name, catalog_.resolve("telemetry." + name, ""));
  }
  col_extra_ = trace_.columns().size();
  if (HostController* controller = host_->controller()) {
    for (const auto& c : controller->columns()) catalog_.add_column(c.name, trace_.add_column(c.name, c.unit), c.unit);
    extra_values_.assign(controller->columns().size(), kNaN);
  }
  for (const auto& [key, value] : stats.items()) {
    if (value.is_number() || value.is_boolean()) catalog_.add_counter(key);
  }
  const auto guards = model.guard_specs();
  for (std::size_t i = 0; i < guards.size(); ++i) {
    catalog_.add_counter("events." + guards[i].name);
    if (guards[i].name.rfind("impact", 0) == 0) guard_impacts_.push_back(i);
  }
  if (!guard_impacts_.empty()) catalog_.add_counter("stopper_contacts");
  for (const std::string& name : host_->counter_names()) catalog_.add_counter(name);
}

void ScenarioRunner::check_signals() {
  const std::string file = scenario_.file.string();
  checkpoints_ = {0.0};  // and the end, always (run())
  for (const auto& a : scenario_.assertions) {
    const SignalRef& ref = catalog_.resolve(a.signal, a.where + ".signal");
    if (!a.ref_signal.empty()) {
      const SignalRef& r = catalog_.resolve(a.ref_signal, a.where + ".ref_signal");
      if (r.kind != SignalRef::Kind::column) throw ConfigError(a.where + ".ref_signal: '" + a.ref_signal + "' is a counter, not a signal over time");
    }
    const bool counter = ref.kind == SignalRef::Kind::counter;
    if (counter && a.metric != "count" && a.metric != "final") {
      throw ConfigError(a.where + ".metric: '" + a.signal + "' is a counter: use count (its increase over the window) or final");
    }
    if (!counter && a.metric == "count") throw ConfigError(a.where + ".metric: count needs a counter; '" + a.signal + "' is a signal over time");
    if (counter) {
      for (const double at : {a.from_s, a.to_s}) {
        if (at < scenario_.duration_s - 1e-9) checkpoints_.push_back(at);
      }
    }
  }
  std::sort(checkpoints_.begin(), checkpoints_.end());
  checkpoints_.erase(std::unique(checkpoints_.begin(), checkpoints_.end()), checkpoints_.end());
  for (std::size_t i = 0; i < scenario_.plot.size(); ++i) {
    const SignalRef& ref = catalog_.resolve(scenario_.plot[i], file + ": plot[" + std::to_string(i) + "]");
    if (ref.kind != SignalRef::Kind::column) throw ConfigError(file + ": plot[" + std::to_string(i) + "]: '" + scenario_.plot[i] + "' is a counter");
  }
  const auto states = nominal_.model->state_specs();
  std::vector<std::pair<std::string, std::string>> state_names;
  for (const auto& [name, value] : scenario_.initial) state_names.emplace_back(name, file + ": initial." + name);
  for (const auto& [name, value] : scenario_.boot_state) state_names.emplace_back(name, file + ": boot_state." + name);
  for (const auto& [name, w] : state_names) {
    const SignalRef& ref = catalog_.resolve(name, w);
    if (ref.kind != SignalRef::Kind::column || ref.column < col_state_ || ref.column >= col_state_ + states.size() || ref.wrap) {
      const std::string list = join(states, [](const auto& s) { return s.name; });
      throw ConfigError(w + ": not a plant state (states: " + list + "; or their _deg variants)");
    }
  }
}

void ScenarioRunner::apply_state(const std::map<std::string, double>& values) {
  if (values.empty()) return;
  PlantSimulator& plant = session_->plant();
  std::vector<double> x(plant.state().begin(), plant.state().end());
  for (const auto& [name, value] : values) {
    const SignalRef& ref = catalog_.resolve(name, "");
    x[ref.column - col_state_] = value / ref.scale;
  }
  session_->place_plant(x);
}

std::map<std::string, double> ScenarioRunner::counters() {
  std::map<std::string, double> out;
  const nlohmann::json stats = session_->stats_json();
  for (const auto& [key, value] : stats.items()) {
    if (value.is_number()) out[key] = value.get<double>();
    if (value.is_boolean()) out[key] = value.get<bool>() ? 1.0 : 0.0;
  }
  const PlantSimulator& plant = session_->plant();
  const auto guards = plant.model().guard_specs();
  double impacts = 0;
  for (std::size_t i = 0; i < guards.size(); ++i) out["events." + guards[i].name] = static_cast<double>(plant.event_counts()[i]);
  for (const std::size_t i : guard_impacts_) impacts += static_cast<double>(plant.event_counts()[i]);
  if (!guard_impacts_.empty()) out["stopper_contacts"] = impacts;
  host_->add_counters(out);
  return out;
}

void ScenarioRunner::take_checkpoints(double t, bool final) {
  if (final) {
    checkpoints_.clear();
    trace_.snapshot(std::max(t, scenario_.duration_s), counters());
    return;
  }
  if (checkpoints_.empty() || checkpoints_.front() > t + 1e-9) return;
  while (!checkpoints_.empty() && checkpoints_.front() <= t + 1e-9) checkpoints_.erase(checkpoints_.begin());
  trace_.snapshot(t, counters());
}

void ScenarioRunner::record_row(double t, const PacketBuffer* telemetry, const PacketBuffer* command, const TextLine* line) {
  PlantSimulator& plant = session_->plant();
  trace_.begin_row(t);
  trace_.set(col_plant_t_, plant.time() - plant_t0_);
  const auto x = plant.state();
  for (std::size_t i = 0; i < x.size(); ++i) trace_.set(col_state_ + i, x[i]);
  const auto u = plant.inputs();
  for (std::size_t i = 0; i < u.size(); ++i) trace_.set(col_input_ + i, u[i]);
  const auto d = plant.disturbances();
  for (std::size_t i = 0; i < d.size(); ++i) trace_.set(col_dist_ + i, d[i]);
  if (!output_columns_.empty()) {
    const std::vector<double> y = plant.outputs();
    for (std::size_t i = 0; i < output_columns_.size(); ++i) trace_.set(col_output_ + i, y[output_columns_[i]]);
  }
  for (std::size_t i = 0; i < protocol_.command.fields().size(); ++i) trace_.set(col_command_ + i, command ? command->get_number(i) : kNaN);
  if (telemetry != nullptr) {
    for (std::size_t i = 0; i < telemetry->layout().fields().size(); ++i) trace_.set(col_telemetry_ + i, telemetry->get_number(i));
  }
  if (line != nullptr) {
    for (std::size_t i = 0; i < line->layout().fields().size(); ++i) trace_.set(col_telemetry_ + i, line->get_number(i));
  }
  if (HostController* controller = host_->controller(); controller != nullptr && command != nullptr) controller->values(extra_values_);
  for (std::size_t i = 0; i < extra_values_.size(); ++i) trace_.set(col_extra_ + i, extra_values_[i]);
  take_checkpoints(t, false);
}

void ScenarioRunner::fire_events(double t, RunResult& result) {
  while (next_event_ < scenario_.events.size() && scenario_.events[next_event_].at_s <= t + 1e-9) {
    const Event& e = scenario_.events[next_event_++];
    nlohmann::json response;
    try {
      response = session_->control(e.request);
    } catch (const std::exception& x) {
      throw std::runtime_error(e.where + "." + e.kind + ": " + x.what());
    }
    result.events.push_back({{"at_s", e.at_s},
                             {"fired_at_s", t},
                             {"plant_t_s", session_->plant().time() - plant_t0_},
                             {"request", e.request},
                             {"response", response}});
  }
}

void ScenarioRunner::judge(RunResult& result) {
  result.pass = true;
  for (std::size_t i = 0; i < scenario_.assertions.size(); ++i) {
    const Assertion& a = scenario_.assertions[i];
    const SignalRef& ref = catalog_.resolve(a.signal, a.where);
    const SignalRef* ref_signal = a.ref_signal.empty() ? nullptr : &catalog_.resolve(a.ref_signal, a.where);
    result.assertions.push_back(evaluate(a, i, ref, ref_signal, trace_));
    result.pass = result.pass && result.assertions.back().pass;
  }
}

RunResult ScenarioRunner::run() {
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  result.name = scenario_.name;
  result.file = scenario_.file;
  result.seed = seed_;
  trace_.reserve_rows(static_cast<std::size_t>(scenario_.duration_s / scenario_.period_s) + 2);
  host_->run(*this, result);
  take_checkpoints(trace_.rows() > 0 ? trace_.t(trace_.rows() - 1) : 0.0, true);
  result.counters = session_->stats_json();
  const IntegratorStats integration = session_->plant().integrator_stats();
  result.counters["integrator"] = {{"steps", integration.steps}, {"rhs_evaluations", integration.rhs_evaluations},
                                   {"restarts", integration.restarts}};
  result.simulated_s = trace_.rows() > 0 ? trace_.t(trace_.rows() - 1) : 0.0;
  judge(result);
  session_->stop();
  result.total_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hilbench::scenario
