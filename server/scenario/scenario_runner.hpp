#pragma once
// Runs one scenario against the device session (ServeSession: plant, MCU engine, faults, control
// handler), exactly as `hilbench serve` would serve it, in lockstep:
//   - in-process controllers talk bytes over a MemoryTransport (inprocess_run.cpp);
//   - an external host ("type": "command") runs as a child process on a real pty (external_host_run.cpp);
//   - a listening host ("type": "listen") for a device that takes no commands and runs its own loop (the
//     Balboa report's sketch): it parses the text lines the device prints (listening_run.cpp).
// Everything is checked when the runner is built (plant, overrides, events against a dry session,
// signals, controller), so a bad file fails before the run starts. Events go through
// ServeSession::control(), the control channel's own handler.
//
// Time: t = 0 at the boot packet; host sample k is at t = k·period (the instant command k arrives in
// lockstep). An event fires at the first sample at or after its at_s, after that sample's reply and
// before the next command; its plant time is in result.json.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "host_controller.hpp"
#include "measurements.hpp"
#include "metrics.hpp"
#include "protocol/text_line_layout.hpp"
#include "scenario_file.hpp"
#include "serve/serve_session.hpp"
#include "signal_catalog.hpp"
#include "trace.hpp"

namespace hilbench::scenario {

struct RunOptions {
  std::filesystem::path out_dir;       // trace.csv, result.json, plot.png (and host.log); empty: none
  std::optional<std::uint64_t> seed;   // overrides the file's
  bool plot = true;
};

struct RunResult {
  std::string name;
  std::filesystem::path file;
  bool pass = false;
  std::vector<AssertionResult> assertions;
  nlohmann::json events = nlohmann::json::array();
  nlohmann::json counters;
  double simulated_s = 0.0, loop_wall_s = 0.0, total_wall_s = 0.0;
  std::uint64_t seed = 1;
  std::string plot_note;  // why there is no plot, if there is none
  [[nodiscard]] nlohmann::json to_json() const;
};

class ScenarioRunner {
 public:
  // Validates everything; ConfigError "FILE: PATH: ..." on the first problem.
  ScenarioRunner(Scenario scenario, RunOptions options);
  ~ScenarioRunner();

  // Runs and judges; std::runtime_error if the scenario could not run (a host that died, I/O).
  RunResult run();
  [[nodiscard]] const Trace& trace() const { return trace_; }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }

 private:
  void build_catalog(const nlohmann::json& stats);
  void check_signals();
  [[nodiscard]] ServeOptions serve_options() const;
  // The device session for the run (a null transport: serve's own, from the options), with the boot
  // state applied before the MCU boots and the parameter overrides after.
  void start_session(ServeOptions options, std::unique_ptr<SerialTransport> transport);
  // telemetry: the latest good packet (nullptr: none this sample); command: what the host sent (nullptr: nothing yet).
  void record_row(double t, const PacketBuffer* telemetry, const PacketBuffer* command, const TextLine* line = nullptr);
  void fire_events(double t, RunResult& result);
  void take_checkpoints(double t, bool final);
  [[nodiscard]] std::map<std::string, double> counters();
  void apply_state(const std::map<std::string, double>& values);
  void apply_initial_state() { apply_state(scenario_.initial); }
  void run_in_process(RunResult& result);
  void run_external(RunResult& result);
  void run_listening(RunResult& result);
  void judge(RunResult& result);

  Scenario scenario_;
  RunOptions options_;
  std::uint64_t seed_;
  PlantDefinition nominal_;  // the plant file as loaded (signal names, designs)
  ProtocolSpec protocol_;
  enum class HostKind { in_process, external, listening };
  HostKind host_ = HostKind::in_process;
  std::vector<std::string> argv_;
  double host_timeout_s_ = 120.0;

  boost::asio::io_context io_;
  std::unique_ptr<ServeSession> session_;
  std::unique_ptr<Measurements> measurements_;
  std::unique_ptr<HostController> controller_;

  Trace trace_;
  SignalCatalog catalog_;
  std::size_t col_plant_t_ = 0, col_state_ = 0, col_input_ = 0, col_dist_ = 0, col_output_ = 0, col_command_ = 0,
              col_telemetry_ = 0, col_extra_ = 0;
  std::vector<std::size_t> output_columns_;  // output index -> used (not a duplicate of a state)
  std::vector<double> extra_values_;
  std::vector<double> checkpoints_;  // sorted counter snapshot instants still to take
  std::size_t next_event_ = 0;
  double plant_t0_ = 0.0;
  std::uint64_t host_bad_replies_ = 0;
  std::uint64_t telemetry_lines_ = 0, other_lines_ = 0;  // a listening host's parsed and other lines
  std::optional<int> host_exit_code_;
  std::vector<std::size_t> guard_impacts_;
};

}  // namespace hilbench::scenario
