// The in-process host: a controller from clients/cpp behind an adapter, talking the device's bytes over a
// MemoryTransport in lockstep. It behaves like a careful lab script: it waits for the banner and the boot
// packet, then per sample encodes one command, and decodes the reply by field name; a reply that is not
// exactly one packet (a fault dropped or added bytes) counts as a bad reply, its bytes are flushed and the
// controller keeps the last good measurement.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "scenario_host.hpp"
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

class InProcessHost final : public ScenarioHost {
 public:
  InProcessHost(const Scenario& scenario, const ProtocolSpec& protocol) {
    const std::string cw = scenario.file.string() + ": controller";
    const RegisteredController* type = ControllerRegistry::instance().find(scenario.controller_type);
    if (type == nullptr) {
      throw ConfigError(cw + ".type: unknown controller '" + scenario.controller_type + "' (known: command, listen, " +
                        ControllerRegistry::instance().known() + ")");
    }
    const std::size_t fields = protocol.command.fields().size();
    if (type->command_fields != 0 && type->command_fields != fields) {
      const std::string names = join(protocol.command.fields(), [](const auto& f) { return f.name; });
      throw ConfigError(cw + ".type: '" + scenario.controller_type + "' drives " + std::to_string(type->command_fields) + " command field" +
                        (type->command_fields == 1 ? "" : "s") + "; protocol '" + protocol.name + "' takes " + std::to_string(fields) + " (" +
                        names + ")");
    }
    std::set<std::string> keys = type->keys;
    keys.insert({"type", "period_s", "measure"});
    reject_unknown_keys(scenario.controller, keys, cw);
    measurements_ = std::make_unique<Measurements>(measure_spec(scenario.controller, protocol.name, cw), protocol.telemetry, scenario.period_s,
                                                   cw + ".measure");
    const ControllerContext ctx{scenario, scenario.controller, cw, *measurements_, protocol.command,
                                [](const std::string& name) { return load_plant(name); }};
    try {
      controller_ = type->create(ctx);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      throw ConfigError(cw + ": " + e.what());
    }
  }

  [[nodiscard]] std::vector<std::string> counter_names() const override { return {"host_bad_replies"}; }
  void add_counters(std::map<std::string, double>& out) const override { out["host_bad_replies"] = static_cast<double>(bad_replies_); }
  [[nodiscard]] HostController* controller() override { return controller_.get(); }

  void run(RunServices& services, RunResult& result) override {
    const Scenario& scenario = services.scenario();
    const ProtocolSpec& protocol = services.protocol();
    auto transport = std::make_unique<MemoryTransport>();
    MemoryTransport* line = transport.get();
    (void)services.start_session(services.serve_options(), std::move(transport));

    PacketBuffer telemetry(protocol.telemetry);
    PacketBuffer command(protocol.command);
    line->host_open(0);
    const std::vector<std::uint8_t> boot = line->host_take();
    const std::string& banner = protocol.banner;
    if (boot.size() != banner.size() + telemetry.size() || !std::equal(banner.begin(), banner.end(), boot.begin()) ||
        !take_last_packet(boot, telemetry)) {
      throw std::runtime_error("the device did not answer the open with its banner and one packet (" + std::to_string(boot.size()) + " bytes)");
    }
    services.begin_at_zero();
    measurements_->update(telemetry);
    const auto loop_start = std::chrono::steady_clock::now();
    services.record_row(0.0, &telemetry, nullptr);
    services.fire_events(0.0, result);
    (void)line->host_take();  // whatever an event at 0 made the device send (a reset's banner)

    const auto samples = static_cast<std::size_t>(std::llround(scenario.duration_s / scenario.period_s));
    std::vector<double> u(command.layout().fields().size());
    for (std::size_t k = 1; k <= samples; ++k) {
      const double t = static_cast<double>(k) * scenario.period_s;
      controller_->command(t, u);
      encode_command(u, command, t);
      line->host_write(command.bytes(), 0);
      const std::vector<std::uint8_t> reply = line->host_take();
      const bool good = reply.size() == telemetry.size();
      if (good) {
        telemetry.assign(reply);
        measurements_->update(telemetry);
      } else {
        ++bad_replies_;
      }
      services.record_row(t, good ? &telemetry : nullptr, &command);
      if (services.events_pending()) {
        services.fire_events(t, result);
        // A reset reboots the device: its banner and boot packet arrive now; the latest packet counts.
        const std::vector<std::uint8_t> extra = line->host_take();
        if (take_last_packet(extra, telemetry)) measurements_->update(telemetry);
      }
    }
    result.loop_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  }

 private:
  std::unique_ptr<Measurements> measurements_;
  std::unique_ptr<HostController> controller_;
  std::uint64_t bad_replies_ = 0;
};

}  // namespace

std::unique_ptr<ScenarioHost> make_in_process_host(const Scenario& scenario, const ProtocolSpec& protocol) {
  return std::make_unique<InProcessHost>(scenario, protocol);
}

}  // namespace hilbench::scenario
