// The in-process host: a controller from clients/cpp behind an adapter, talking the device's bytes over a
// MemoryTransport in lockstep. It behaves like a careful lab script: it waits for the banner and the boot
// packet, then per sample encodes one command, and decodes the reply by field name; a reply that is not
// exactly one packet (a fault dropped or added bytes) counts as a bad reply, its bytes are flushed and the
// controller keeps the last good measurement.
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "scenario_runner.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::scenario {

namespace {
// The last whole packet at the end of what the device sent (after a banner or a reboot's banner).
bool take_last_packet(const std::vector<std::uint8_t>& bytes, PacketBuffer& packet) {
  if (bytes.size() < packet.size()) return false;
  packet.assign(std::span<const std::uint8_t>(bytes).last(packet.size()));
  return true;
}

// An integer field cannot carry NaN or a value beyond 64 bits (the codec refuses the C cast it would be):
// that is the controller's fault, named, not a crash.
void encode_command(std::span<const double> u, PacketBuffer& command, double t) {
  for (std::size_t i = 0; i < u.size(); ++i) {
    try {
      command.set_number(i, u[i]);
    } catch (const std::out_of_range&) {
      throw std::runtime_error("the controller's command field '" + command.layout().field(i).name + "' at t = " + std::to_string(t) +
                               " s is " + std::to_string(u[i]) + ", which the field cannot carry");
    }
  }
}
}  // namespace

void ScenarioRunner::run_in_process(RunResult& result) {
  auto transport = std::make_unique<MemoryTransport>();
  MemoryTransport* line = transport.get();
  start_session(serve_options(), std::move(transport));

  PacketBuffer telemetry(protocol_.telemetry);
  PacketBuffer command(protocol_.command);
  line->host_open(0);
  const std::vector<std::uint8_t> boot = line->host_take();
  const std::string banner = protocol_.banner;
  if (boot.size() != banner.size() + telemetry.size() || !std::equal(banner.begin(), banner.end(), boot.begin()) ||
      !take_last_packet(boot, telemetry)) {
    throw std::runtime_error("the device did not answer the open with its banner and one packet (" + std::to_string(boot.size()) + " bytes)");
  }
  plant_t0_ = session_->plant().time();
  apply_initial_state();
  measurements_->update(telemetry);
  const auto loop_start = std::chrono::steady_clock::now();
  record_row(0.0, &telemetry, nullptr);
  fire_events(0.0, result);
  (void)line->host_take();  // whatever an event at 0 made the device send (a reset's banner)

  const auto samples = static_cast<std::size_t>(std::llround(scenario_.duration_s / scenario_.period_s));
  std::vector<double> u(command.layout().fields().size());
  for (std::size_t k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k) * scenario_.period_s;
    controller_->command(t, u);
    encode_command(u, command, t);
    line->host_write(command.bytes(), 0);
    const std::vector<std::uint8_t> reply = line->host_take();
    const bool good = reply.size() == telemetry.size();
    if (good) {
      telemetry.assign(reply);
      measurements_->update(telemetry);
    } else {
      ++host_bad_replies_;
    }
    record_row(t, good ? &telemetry : nullptr, &command);
    if (next_event_ < scenario_.events.size()) {
      fire_events(t, result);
      // A reset reboots the device: its banner and boot packet arrive now; the latest packet counts.
      const std::vector<std::uint8_t> extra = line->host_take();
      if (take_last_packet(extra, telemetry)) measurements_->update(telemetry);
    }
  }
  result.loop_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
}

}  // namespace hilbench::scenario
