#pragma once
// A scenario file (fixtures/scenarios/NAME.json): plant, initial state, controller, a schedule of events
// and the assertions that judge the run. Parsing is strict and complete before anything runs: every
// message names the file and the JSON path ("aero.json: assert[2].metric: unknown metric 'median' ...").
// This layer only checks structure and times; signal, plant and controller names are checked against the
// loaded plant, protocol and controller by scenario_check (which needs them built).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "serve/serve_options.hpp"

namespace hilbench::scenario {

// A value over time: a constant, or steps [[t0, v0], [t1, v1], ...] (v_i from t_i on).
struct Schedule {
  std::vector<std::pair<double, double>> steps;
  [[nodiscard]] double at(double t) const;
  [[nodiscard]] bool constant() const { return steps.size() == 1; }
};
// Parses a number or [[t, v], ...] (t increasing, the first at 0 or a constant); `where` names the path.
[[nodiscard]] Schedule parse_schedule(const nlohmann::json& value, const std::string& where);

struct Event {
  double at_s = 0.0;
  std::string kind;          // tap, fault, clear, set, torque, hold, release, reset
  nlohmann::json request;    // the control-channel request it becomes ({"cmd": kind, ...})
  std::string where;         // "file: events[i]"
};

struct Assertion {
  std::string signal, metric;
  double from_s = 0.0, to_s = 0.0;  // window; to_s defaults to the run's end
  std::optional<double> below, above, near, tol;
  // Metric parameters: reference (number or schedule, or another signal), band, rise limits.
  std::optional<Schedule> ref;
  std::string ref_signal;
  std::optional<double> band;
  double rise_low_pct = 10.0, rise_high_pct = 90.0;
  std::string where;         // "file: assert[i]"
  nlohmann::json source;     // as written, for result.json
};

struct Scenario {
  std::filesystem::path file;
  std::string name, description;
  std::string plant;                               // preset or path (relative paths: to the scenario file)
  nlohmann::json overrides = nlohmann::json::object();  // {"params": {...}}
  std::map<std::string, double> initial;           // true state at t = 0 (after the boot packet), by signal name
  std::map<std::string, double> boot_state;        // true state while the MCU boots (it zeroes its sensors there)
  ClockMode clock = ClockMode::lockstep;
  double duration_s = 0.0;
  double boot_ms = 2000.0;
  std::uint64_t seed = 1;
  nlohmann::json controller;                       // the controller section (type-specific keys checked by it)
  std::string controller_type;
  double period_s = 0.0;                           // the host's sample period (controller.period_s)
  std::vector<Event> events;                       // sorted by at_s (stable)
  std::vector<Assertion> assertions;
  std::vector<std::string> plot;                   // extra signals to plot besides the asserted ones
  std::vector<std::string> tags;                   // for `hilbench suite --tag / --exclude-tag`
};

// Reads and checks the structure; ConfigError "FILE: PATH: what" on the first problem.
[[nodiscard]] Scenario load_scenario(const std::filesystem::path& file);

// The metric names the parser knows (metrics.cpp evaluates them).
[[nodiscard]] const std::vector<std::string>& known_metrics();

}  // namespace hilbench::scenario
