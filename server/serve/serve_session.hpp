#pragma once
// One running emulated device behind a transport: the device (plant, firmware, MCU engine, faults,
// record), its clock (real or lockstep), the line to the host (its speed, the wire faults), the control
// channel and the dashboard, on one Boost.Asio io_context (the I/O thread) plus, in real clock, the
// real-time release thread.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "bench_clock.hpp"
#include "control/control_dispatch.hpp"
#include "control/control_server.hpp"
#include "control_commands.hpp"
#include "device/device.hpp"
#include "host_line.hpp"
#include "http/dashboard_server.hpp"
#include "serve_options.hpp"
#include "serve_trace.hpp"
#include "transport/serial_transport.hpp"
#include "wire_faults.hpp"

namespace hilbench {

class ServeSession final : private ControlTarget {
 public:
  ServeSession(boost::asio::io_context& io, const ServeOptions& options);
  // With a transport of the caller's (an in-process host); the transport options are then ignored.
  ServeSession(boost::asio::io_context& io, const ServeOptions& options, std::unique_ptr<SerialTransport> transport);
  ~ServeSession() override;

  // Starts serving; returns the ready line (without newline).
  std::string start();
  void stop();

  [[nodiscard]] std::int64_t now_ns() const { return clock_->now_ns(); }  // bench time
  // Counters and timing statistics (printed at exit; the control channel serves them live).
  [[nodiscard]] nlohmann::json stats_json();
  // One control-channel request (already past the envelope checks); ConfigError names what was wrong.
  [[nodiscard]] nlohmann::json control(const nlohmann::json& request);
  // The web dashboard (--http): what the page describes, and one state frame of the stream. A frame
  // is sampled on the I/O thread under the engine's lock, never touches the release thread's lock.
  [[nodiscard]] nlohmann::json dashboard_info();
  [[nodiscard]] nlohmann::json dashboard_frame();
  [[nodiscard]] std::uint64_t packets_sent() const { return packets_sent_.load(); }
  // The device's own dashboard (--http), as bound; "" without one.
  [[nodiscard]] std::string http_endpoint() const { return http_ ? http_->endpoint() : ""; }
  // Whether a host has the port open now (a lab's grid shows it).
  [[nodiscard]] bool host_connected() const { return host_connected_.load(); }
  // For in-process runners (scenarios) between host commands in lockstep, on the session's own thread:
  // the device (plant: true state, initial-state edits; engine: last command and telemetry bytes).
  [[nodiscard]] Device& device() override { return *device_; }
  [[nodiscard]] PlantSimulator& plant() { return device_->plant(); }
  [[nodiscard]] const McuEngine& engine() const { return device_->engine(); }
  [[nodiscard]] const ProtocolSpec& protocol() const { return device_->protocol(); }
  // Places the plant in the true state x now (a scenario's boot and initial state), as a journaled input.
  void place_plant(std::span<const double> x);
  // Lockstep, for a host that only listens to a device without commands: runs the device up to bench
  // time t (McuEngine::listen_until) and writes what it printed to the transport.
  void listen_until(std::int64_t t);

 private:
  // ControlTarget
  double plant_now_s() override;
  [[nodiscard]] nlohmann::json state() override;
  BenchNs reset_mcu() override;
  void inject_garbage(std::size_t count) override;
  void reset_timing() override { clock_->reset_timing(); }

  void on_opened(std::int64_t mono);
  void on_closed(std::int64_t mono);
  void on_received(std::span<const std::uint8_t> bytes, std::int64_t mono);
  void handle_open(std::int64_t mono);   // caller holds mutex_
  void apply_pending_open();              // caller holds mutex_
  void pump();                            // hand scheduled bytes on; arm the event timer (caller holds mutex_)
  void arm_timer(BenchNs wake_bench);
  void on_packet_done(const std::shared_ptr<PacketRecord>& record, std::int64_t actual_ns, bool delivered);
  void wire_out(std::vector<ScheduledByte>& bytes);

  boost::asio::io_context& io_;
  ServeOptions options_;
  std::unique_ptr<BenchClock> clock_;
  std::unique_ptr<Device> device_;
  std::unique_ptr<SerialTransport> transport_;
  std::unique_ptr<HostLine> line_;
  std::unique_ptr<WireFaults> wire_;
  std::unique_ptr<ServeTrace> trace_;  // --vcd; after device_, so it detaches before the device goes
  boost::asio::steady_timer event_timer_;
  // Lockstep on a pty: the host's open is handled once it has settled (see on_opened).
  boost::asio::steady_timer open_settle_timer_;
  std::optional<std::int64_t> pending_open_mono_;
  std::optional<BenchNs> edit_present_;  // the present of the control request being handled
  ControlDispatcher dispatcher_;  // every control request, from the channel or the dashboard
  std::unique_ptr<ControlServer> control_;
  std::unique_ptr<DashboardServer> http_;
  std::recursive_mutex mutex_;  // the device; the control channel shares it
  std::atomic<std::uint64_t> packets_sent_{0};
  std::atomic<bool> host_connected_{false};
  std::uint64_t host_held_back_ = 0;  // reads paused for a host writing faster than the wire (under mutex_)
  bool stopped_ = false;
};

}  // namespace hilbench
