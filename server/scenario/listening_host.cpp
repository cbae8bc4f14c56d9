// The listening host: for a device that takes no commands and runs its own loop (the Balboa report's
// sketch, balboa-seed002-firmware), the host only reads. In lockstep there are no host bytes to pace the
// device, so the host's sample instants are the clock: at sample k the device has run up to k·period
// after t = 0, and every line it printed by then is parsed with the protocol's text layout (a line that
// does not parse, "Starting", is counted as another line). The row's telemetry is the latest line.
//
// t = 0 is when the host has opened the port and the device is past its setup (Serial.begin), since
// a device like this prints no banner packet to mark it; boot_state holds during the boot, initial is
// placed at t = 0.
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "scenario_host.hpp"
#include "scenario_runner.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::scenario {

namespace {

class ListeningHost final : public ScenarioHost {
 public:
  ListeningHost(const Scenario& scenario, const ProtocolSpec& protocol) {
    const std::string cw = scenario.file.string() + ": controller";
    reject_unknown_keys(scenario.controller, {"type", "period_s"}, cw);
    if (!protocol.command.fields().empty() || !protocol.telemetry_line) {
      throw ConfigError(cw + ".type: listen is for a device that takes no commands and prints text lines; protocol '" + protocol.name +
                        "' takes commands: drive it with a controller");
    }
  }

  [[nodiscard]] std::vector<std::string> counter_names() const override { return {"telemetry_lines", "other_lines"}; }
  void add_counters(std::map<std::string, double>& out) const override {
    out["telemetry_lines"] = static_cast<double>(telemetry_lines_);
    out["other_lines"] = static_cast<double>(other_lines_);
  }
  void run(RunServices& services, RunResult& result) override;

 private:
  std::uint64_t telemetry_lines_ = 0, other_lines_ = 0;  // parsed lines, and other lines ("Starting")
};

}  // namespace

void ListeningHost::run(RunServices& services, RunResult& result) {
  const Scenario& scenario = services.scenario();
  const ProtocolSpec& protocol = services.protocol();
  auto transport = std::make_unique<MemoryTransport>();
  MemoryTransport* host = transport.get();
  ServeSession& session = services.start_session(services.serve_options(), std::move(transport));
  host->host_open(0);
  const std::int64_t origin = session.engine().lockstep_time();
  services.begin_at_zero();

  TextLine telemetry(*protocol.telemetry_line);
  const std::string& terminator = protocol.telemetry_line->terminator();
  std::string pending;
  bool have_line = false;
  const auto read_lines = [&] {
    const std::vector<std::uint8_t> bytes = host->host_take();
    pending.append(bytes.begin(), bytes.end());
    for (std::size_t end = pending.find(terminator); end != std::string::npos; end = pending.find(terminator)) {
      const std::string line = pending.substr(0, end);
      pending.erase(0, end + terminator.size());
      try {
        telemetry.parse(line);
        have_line = true;
        ++telemetry_lines_;
      } catch (const std::invalid_argument&) {
        ++other_lines_;
      }
    }
  };

  const auto loop_start = std::chrono::steady_clock::now();
  read_lines();
  services.record_row(0.0, nullptr, nullptr, have_line ? &telemetry : nullptr);
  services.fire_events(0.0, result);
  const auto samples = static_cast<std::size_t>(std::llround(scenario.duration_s / scenario.period_s));
  for (std::size_t k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k) * scenario.period_s;
    session.listen_until(origin + from_seconds(t));
    read_lines();
    services.record_row(t, nullptr, nullptr, have_line ? &telemetry : nullptr);
    services.fire_events(t, result);
  }
  result.loop_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
}

std::unique_ptr<ScenarioHost> make_listening_host(const Scenario& scenario, const ProtocolSpec& protocol) {
  return std::make_unique<ListeningHost>(scenario, protocol);
}

}  // namespace hilbench::scenario
