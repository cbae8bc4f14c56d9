#pragma once
// The host side of a scenario run, one implementation per kind of host:
//   - in process: a controller from clients/cpp behind an adapter, over a MemoryTransport (inprocess_host.cpp);
//   - external ("type": "command"): a program of the user's as a child process on a real pty (external_host.cpp);
//   - listening ("type": "listen"): reads the text lines of a device that takes no commands (listening_host.cpp).
// A host checks its own part of the scenario's "controller" section when it is made, drives the run
// through RunServices (the runner's session, trace and events), and names the counters it adds.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>

#include "host_controller.hpp"
#include "protocol/packet_codec.hpp"
#include "protocol/packet_layout.hpp"
#include "protocol/text_line_layout.hpp"
#include "scenario_file.hpp"
#include "serve/serve_session.hpp"

namespace hilbench::scenario {

struct RunResult;

// What the runner offers a host while it runs.
class RunServices {
 public:
  [[nodiscard]] virtual const Scenario& scenario() const = 0;
  [[nodiscard]] virtual const ProtocolSpec& protocol() const = 0;
  [[nodiscard]] virtual const std::filesystem::path& out_dir() const = 0;  // empty: the run writes no outputs
  [[nodiscard]] virtual boost::asio::io_context& io() = 0;
  // The session's options as the scenario sets them (lockstep at the host's period, seed, boot, overrides).
  [[nodiscard]] virtual ServeOptions serve_options() const = 0;
  // Builds the device session (a null transport: serve's own, from the options), with the boot state
  // applied before the MCU boots and the parameter overrides after.
  virtual ServeSession& start_session(ServeOptions options, std::unique_ptr<SerialTransport> transport) = 0;
  [[nodiscard]] virtual ServeSession& session() = 0;
  // t = 0: the plant's clock origin for the trace, and the scenario's initial state placed.
  virtual void begin_at_zero() = 0;
  // One trace row at host time t. telemetry: the latest good packet (nullptr: none this sample);
  // command: what the host sent (nullptr: nothing yet); line: a listening host's latest text line.
  virtual void record_row(double t, const PacketBuffer* telemetry, const PacketBuffer* command, const TextLine* line = nullptr) = 0;
  // Fires every event due at t, through the session's control handler.
  virtual void fire_events(double t, RunResult& result) = 0;
  [[nodiscard]] virtual bool events_pending() const = 0;

 protected:
  ~RunServices() = default;
};

class ScenarioHost {
 public:
  virtual ~ScenarioHost() = default;
  // Runs the whole scenario (boot, samples to duration_s); sets result.loop_wall_s. std::runtime_error
  // if it could not (a host that died, a device that did not answer).
  virtual void run(RunServices& services, RunResult& result) = 0;
  // The counters this host adds to the session's (for assertions), with their values now.
  [[nodiscard]] virtual std::vector<std::string> counter_names() const = 0;
  virtual void add_counters(std::map<std::string, double>& out) const = 0;
  // An in-process controller (its extra trace columns); nullptr for the other hosts.
  [[nodiscard]] virtual HostController* controller() { return nullptr; }
};

// The host for the scenario's controller type, its section checked; ConfigError naming FILE: controller.KEY.
[[nodiscard]] std::unique_ptr<ScenarioHost> make_scenario_host(const Scenario& scenario, const ProtocolSpec& protocol);

[[nodiscard]] std::unique_ptr<ScenarioHost> make_in_process_host(const Scenario& scenario, const ProtocolSpec& protocol);
[[nodiscard]] std::unique_ptr<ScenarioHost> make_external_host(const Scenario& scenario, const ProtocolSpec& protocol);
[[nodiscard]] std::unique_ptr<ScenarioHost> make_listening_host(const Scenario& scenario, const ProtocolSpec& protocol);

}  // namespace hilbench::scenario
