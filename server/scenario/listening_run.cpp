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

#include "scenario_runner.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::scenario {

void ScenarioRunner::run_listening(RunResult& result) {
  auto transport = std::make_unique<MemoryTransport>();
  MemoryTransport* host = transport.get();
  start_session(serve_options(), std::move(transport));
  host->host_open(0);
  const std::int64_t origin = session_->engine().lockstep_time();
  plant_t0_ = session_->plant().time();
  apply_initial_state();

  TextLine telemetry(*protocol_.telemetry_line);
  const std::string& terminator = protocol_.telemetry_line->terminator();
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
  record_row(0.0, nullptr, nullptr, have_line ? &telemetry : nullptr);
  fire_events(0.0, result);
  const auto samples = static_cast<std::size_t>(std::llround(scenario_.duration_s / scenario_.period_s));
  for (std::size_t k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k) * scenario_.period_s;
    session_->listen_until(origin + from_seconds(t));
    read_lines();
    record_row(t, nullptr, nullptr, have_line ? &telemetry : nullptr);
    fire_events(t, result);
  }
  result.loop_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
}

}  // namespace hilbench::scenario
