#pragma once
// Runs one scenario against the device session (ServeSession: plant, MCU engine, faults, control
// handler), exactly as `hilbench serve` would serve it, in lockstep, with the scenario's host
// (scenario_host.hpp: an in-process controller, an external program on a pty, or a listener).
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
#include "scenario_host.hpp"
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

class ScenarioRunner final : private RunServices {
 public:
  // Validates everything; ConfigError "FILE: PATH: ..." on the first problem.
  ScenarioRunner(Scenario scenario, RunOptions options);
  ~ScenarioRunner();

  // Runs and judges; std::runtime_error if the scenario could not run (a host that died, I/O).
  RunResult run();
  [[nodiscard]] const Trace& trace() const { return trace_; }
  [[nodiscard]] const Scenario& scenario() const override { return scenario_; }

 private:
  // RunServices: what the host drives (scenario_host.hpp).
  [[nodiscard]] const ProtocolSpec& protocol() const override { return protocol_; }
  [[nodiscard]] const std::filesystem::path& out_dir() const override { return options_.out_dir; }
  [[nodiscard]] boost::asio::io_context& io() override { return io_; }
  [[nodiscard]] ServeOptions serve_options() const override;
  ServeSession& start_session(ServeOptions options, std::unique_ptr<SerialTransport> transport) override;
  [[nodiscard]] ServeSession& session() override { return *session_; }
  void begin_at_zero() override;
  void record_row(double t, const PacketBuffer* telemetry, const PacketBuffer* command, const TextLine* line = nullptr) override;
  void fire_events(double t, RunResult& result) override;
  [[nodiscard]] bool events_pending() const override { return next_event_ < scenario_.events.size(); }

  void build_catalog(const nlohmann::json& stats);
  void check_signals();
  void take_checkpoints(double t, bool final);
  [[nodiscard]] std::map<std::string, double> counters();
  void apply_state(const std::map<std::string, double>& values);
  void judge(RunResult& result);

  Scenario scenario_;
  RunOptions options_;
  std::uint64_t seed_;
  PlantDefinition nominal_;  // the plant file as loaded (signal names, designs)
  ProtocolSpec protocol_;
  std::unique_ptr<ScenarioHost> host_;

  boost::asio::io_context io_;
  std::unique_ptr<ServeSession> session_;

  Trace trace_;
  SignalCatalog catalog_;
  std::size_t col_plant_t_ = 0, col_state_ = 0, col_input_ = 0, col_dist_ = 0, col_output_ = 0, col_command_ = 0,
              col_telemetry_ = 0, col_extra_ = 0;
  std::vector<std::size_t> output_columns_;  // output index -> used (not a duplicate of a state)
  std::vector<double> extra_values_;
  std::vector<double> checkpoints_;  // sorted counter snapshot instants still to take
  std::size_t next_event_ = 0;
  double plant_t0_ = 0.0;
  std::vector<std::size_t> guard_impacts_;
};

}  // namespace hilbench::scenario
