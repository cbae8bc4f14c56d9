#include "firmware_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include "avr_machine.hpp"
#include "exchange_timer.hpp"
#include "firmware_trace.hpp"
#include "gdb_stub.hpp"
#include "host_events.hpp"
#include "simulation_pacer.hpp"
#include "core/config_error.hpp"
#include "device/device_spec.hpp"
#include "inprocess_device.hpp"
#include "protocol/packet_layout.hpp"
#include "realtime/realtime_thread.hpp"
#include "simavr_board.hpp"
#include "transport/serial_transport.hpp"
#include "uart_bridge.hpp"

namespace hilbench {

namespace {

constexpr std::int64_t kNever = SimulationPacer::kNever;
constexpr std::int64_t kChunkNs = 1'000'000;  // at most 1 ms simulated between looks at the host
constexpr std::int64_t kXoffRetryNs = 4'000;   // UART FIFO full: look again after this much simulated time
constexpr std::uint32_t kHaltedPollUs = 10'000;  // halted by the debugger: look at the host this often

std::int64_t ns(double seconds) { return static_cast<std::int64_t>(seconds * 1e9); }

// The firmware, its machine and UART bridge, the board and plant (device role) or the in-process device
// (controller role), run on one thread; the pacer decides how far each step runs, the exchange timer
// measures the device role's cycle.
class Simulation {
 public:
  // `transport`: the firmware's UART0 on a pty or tty; null with an in-process device (role controller).
  Simulation(const FirmwareRunOptions& options, const AvrImage& image, SerialTransport* transport)
      : options_(options),
        transport_(transport),
        machine_(image, options.mcu, options.frequency_hz),
        uart_(machine_.avr()),
        pacer_(options.clock, options.ts_s, options.group_bytes) {
    uart_.set_clock([this] { return machine_.now_ns(); });
    if (options.in_process) {
      device_ = std::make_unique<InProcessDevice>(
          InProcessDeviceOptions{options.plant, options.seed, options.device_boot_ms, options.record});
    }
    if (options.role == FirmwareRole::device) {
      // The board the device's firmware runs on, wired to the plant: --plant decides both.
      DeviceSpec spec = load_device_spec(options.plant);
      const SimavrBoardKind* board = SimavrBoardRegistry::instance().find(spec.firmware->name);
      if (board == nullptr) {
        throw ConfigError("--role device: plant " + options.plant + " is served as " + spec.describe() +
                          ", and hilbench firmware has no simavr board for it (boards: " + SimavrBoardRegistry::instance().known() + ")");
      }
      plant_ = std::make_unique<PlantSimulator>(std::move(spec.plant.model), spec.plant.integrator);
      plant_->reset(0.0);
      board_ = board->create(machine_, *plant_, spec);
      exchanges_.emplace(options.group_bytes);
      if (options.potentiometer_percent && !board_->set_board_input("pot", *options.potentiometer_percent)) {
        throw ConfigError("--pot: the " + spec.device + " board has no potentiometer");
      }
    }
    if (!options.vcd.empty()) attach_trace();
    if (device_) device_->power_on(machine_.now_ns());
    if (!options.gdb.empty()) gdb_ = std::make_unique<GdbStub>(machine_.avr(), options.gdb, options.gdb_wait);
    power_on();
  }

  [[nodiscard]] std::string gdb_address() const { return gdb_ ? gdb_->address() : std::string(); }

  HostEvents& events() { return events_; }

  void run(const std::atomic<bool>& stop) {
    pacer_.start();
    started_ = monotonic_ns();
    const std::int64_t stop_at = options_.stop_after_s ? ns(*options_.stop_after_s) : kNever;
    while (!stop.load()) {
      std::int64_t now = machine_.now_ns();
      if (now >= stop_at) break;
      if (gdb_ && gdb_->halted()) {
        while_halted(stop);
        continue;
      }
      // Lockstep with the device in process: both boards run on simavr's clock, freely.
      std::int64_t horizon = pacer_.horizon(now, device_ != nullptr);
      if (awaiting_host_) horizon = now;
      horizon = std::min({horizon, stop_at, now + kChunkNs});
      const std::int64_t due = uart_.feed(now);
      // A byte the receiver FIFO cannot take yet (the host wrote more than simavr's 64) is retried every
      // few microseconds instead of every cycle: the firmware drains one per byte time (40 us at 250000).
      if (due >= 0) horizon = std::min(horizon, std::max(due, now + (uart_.accepting() ? 1 : kXoffRetryNs)));
      check_watchdog(now);

      if (horizon > now) {
        run_to(horizon);
        if (trace_) trace_->extend(machine_.now_ns());
        flush_tx();
        pump_device();
        handle(events_.take(0, stop));
        continue;
      }
      flush_tx();
      // Nothing to simulate yet: real clock, the wall has to catch up; lockstep, the host has to write.
      handle(events_.take(pacer_.wake_at(now), stop));
    }
    flush_tx();
    if (exchanges_) exchanges_->finish(uart_.frame_ns());
    if (trace_) trace_->close(machine_.now_ns());
    wall_end_ = monotonic_ns();
  }

  [[nodiscard]] nlohmann::json stats() const {
    const double sim_s = static_cast<double>(machine_.now_ns()) * 1e-9;
    const double wall_s = static_cast<double>((wall_end_ > 0 ? wall_end_ : monotonic_ns()) - started_) * 1e-9;
    nlohmann::json j = {{"simulated_s", sim_s},
                        {"wall_s", wall_s},
                        {"speed", wall_s > 0 ? sim_s / wall_s : 0.0},
                        {"cycles", machine_.cycles()},
                        {"resets", resets_},
                        {"uart_rx_bytes", uart_.rx_bytes()},
                        {"uart_tx_bytes", uart_.tx_bytes()},
                        {"tx_refused_by_host", tx_refused_}};
    pacer_.add_stats(j);
    if (exchanges_) exchanges_->add_stats(j);
    if (device_) j["device"] = device_->stats();
    if (trace_) trace_->add_stats(j);
    if (gdb_) {
      j["gdb_halts"] = halts_;
      j["gdb_halted_wall_s"] = static_cast<double>(halted_wall_ns_) * 1e-9;
    }
    if (board_) {
      j["uart_baud"] = uart_.baud();
      board_->add_stats(j);
    }
    return j;
  }

 private:
  [[nodiscard]] bool resets_on_open() const {
    return options_.role == FirmwareRole::device && options_.reset_on_open && transport_ != nullptr && transport_->sees_open();
  }

  // In lockstep a device that resets on open waits for the host before running at all, so a run does
  // not depend on how long the host took to open the port (the plant starts at rest at the open).
  void power_on() {
    reset_line();
    awaiting_host_ = options_.clock == ClockMode::lockstep && resets_on_open();
  }

  // --vcd: the trace sees the UART from here, the board its pins and plant, the device its engine.
  void attach_trace() {
    const PlantSimulator* plant = plant_ ? plant_.get() : device_ ? &device_->plant() : nullptr;
    trace_ = std::make_unique<FirmwareTrace>(
        FirmwareTraceSetup{options_.vcd, options_.vcd_signals, options_.role == FirmwareRole::device, options_.in_process}, machine_.avr(),
        [this] { return machine_.now_ns(); }, plant);
    if (board_) board_->attach_trace(*trace_);
    if (device_) device_->engine().set_trace(trace_->device());
    uart_.set_rx_observer([this](std::uint8_t value, std::int64_t t) { trace_->uart_rx(t, value, uart_.baud()); });
  }

  // The debugger has the MCU halted: simavr executes nothing, so simulated time stands still. Lockstep:
  // the plant and the in-process device are on that clock and wait too. Real clock: the world does not
  // wait for a halted chip; the halted wall time is added to the simulated clock as time the CPU was
  // held (as in reset), so the plant and the in-process device move on and host bytes queue up, as on a
  // rig. The UART watchdog counts only time the CPU ran.
  void while_halted(const std::atomic<bool>& stop) {
    if (!in_halt_) ++halts_;
    in_halt_ = true;
    const std::int64_t before = monotonic_ns();
    gdb_->serve(kHaltedPollUs);
    const std::int64_t waited = monotonic_ns() - before;
    halted_wall_ns_ += waited;
    if (options_.clock == ClockMode::real) {
      machine_.hold(waited);
      halted_since_reset_ns_ += waited;
      pump_device();
    }
    handle(events_.take(0, stop));
    if (!gdb_->halted()) in_halt_ = false;
  }

  void reset_line() {
    halted_since_reset_ns_ = 0;
    if (resets_ > 0) machine_.reset();
    ++resets_;
    uart_.clear_rx();
    uart_.after_reset();
    reset_at_ = machine_.now_ns();
    machine_.hold(ns(options_.bootloader_ms * 1e-3));
    pacer_.after_reset();
    if (exchanges_) exchanges_->after_reset();
  }

  void check_watchdog(std::int64_t now) {
    if (uart_.transmitted_since_reset()) return;
    const std::int64_t limit = reset_at_ + ns(options_.uart_timeout_s) + ns(options_.bootloader_ms * 1e-3) + halted_since_reset_ns_;
    if (now > limit) {
      throw std::runtime_error("watchdog: the firmware sent nothing on UART0 within " + std::to_string(options_.uart_timeout_s) +
                               " simulated seconds of reset (does it call Serial.begin()? right --mcu/--freq?); see --uart-timeout");
    }
  }

  void run_to(std::int64_t horizon) {
    const std::int64_t now = machine_.now_ns();
    const auto cycles = static_cast<std::uint64_t>((static_cast<double>(horizon - now) * 1e-9) * machine_.frequency());
    const std::uint64_t target = machine_.cycles() + std::max<std::uint64_t>(cycles, 1);
    if (gdb_) {
      // simavr's stub checks its breakpoints before every instruction; a hit (or a step) halts.
      while (machine_.cycles() < target && !gdb_->halted()) {
        machine_.step();
        if (board_) board_->after_step();
      }
    } else if (board_) {
      while (machine_.cycles() < target) {
        machine_.step();
        board_->after_step();
      }
    } else {
      while (machine_.cycles() < target) machine_.step();
    }
  }

  void flush_tx() {
    const auto tx = uart_.take_tx();
    if (tx.empty()) return;
    pacer_.firmware_sent(tx.front().t_ns);
    if (trace_) {
      for (const TimedByte& b : tx) trace_->uart_tx(b.t_ns, b.value, uart_.baud());
    }
    if (exchanges_) exchanges_->firmware_sent(tx.back().t_ns);
    if (device_) {
      send_to_device(tx);
      return;
    }
    std::vector<std::uint8_t> bytes(tx.size());
    std::transform(tx.begin(), tx.end(), bytes.begin(), [](const TimedByte& b) { return b.value; });
    const std::size_t written = transport_->write(bytes);
    tx_refused_ += bytes.size() - written;
  }

  // The firmware's bytes to the in-process device, in bursts: a byte that starts within about one frame
  // of the previous one continues its burst (the device's receiver times a burst's bytes back to back,
  // as it does a host's write), a later one starts the next.
  void send_to_device(const std::vector<TimedByte>& tx) {
    const double baud = uart_.baud();
    const std::int64_t frame_ns = uart_.frame_ns();
    std::vector<std::uint8_t> burst;
    std::int64_t burst_start = 0, previous = 0;
    for (const TimedByte& b : tx) {
      if (!burst.empty() && b.t_ns - previous > frame_ns + frame_ns / 2) {
        device_->receive(burst, burst_start, baud);
        burst.clear();
      }
      if (burst.empty()) burst_start = b.t_ns;
      burst.push_back(b.value);
      previous = b.t_ns;
    }
    if (!burst.empty()) device_->receive(burst, burst_start, baud);
  }

  // The in-process device runs up to the firmware's present; its bytes reach the firmware's receiver
  // when each is complete on the wire (UartBridge::feed delivers them then).
  void pump_device() {
    if (!device_) return;
    const std::vector<TimedByte> bytes = device_->advance(machine_.now_ns());
    // Bytes before the firmware's Serial.begin meet a receiver that is off (simavr drops them, as the chip
    // does); once it listens, it must listen at the device's speed.
    if (!bytes.empty() && uart_.receiver_enabled()) device_->check_line(uart_.baud());
    for (const TimedByte& b : bytes) uart_.push_rx(b.value, b.t_ns);
  }

  void handle(std::deque<HostEvent> events) {
    for (auto& e : events) {
      switch (e.kind) {
        case HostEvent::Kind::opened:
          // A USB Uno's DTR: the host opening the port pulses the reset line.
          if (resets_on_open()) {
            flush_tx();
            if (awaiting_host_) {
              awaiting_host_ = false;  // lockstep: power-on is the host's open, at simulated time 0
            } else {
              reset_line();
            }
          }
          break;
        case HostEvent::Kind::closed:
          break;
        case HostEvent::Kind::bytes:
          for (const std::uint8_t b : e.bytes) {
            const std::int64_t t = pacer_.arrival(machine_.now_ns());
            if (exchanges_) exchanges_->host_byte(t, uart_.frame_ns());
            uart_.push_rx(b, t);
          }
          break;
      }
    }
  }

  const FirmwareRunOptions& options_;
  SerialTransport* transport_;
  AvrMachine machine_;
  UartBridge uart_;
  std::unique_ptr<PlantSimulator> plant_;
  std::unique_ptr<SimavrBoard> board_;
  std::unique_ptr<InProcessDevice> device_;
  HostEvents events_;
  SimulationPacer pacer_;
  std::optional<ExchangeTimer> exchanges_;  // device role
  std::unique_ptr<FirmwareTrace> trace_;     // --vcd; after board_ and device_, which report to it
  std::unique_ptr<GdbStub> gdb_;             // --gdb
  std::uint64_t halts_ = 0;                  // times the debugger halted the MCU
  bool in_halt_ = false;
  std::int64_t halted_wall_ns_ = 0;
  std::int64_t halted_since_reset_ns_ = 0;   // real clock: held time the watchdog does not count

  std::int64_t started_ = 0;
  std::int64_t wall_end_ = 0;
  std::int64_t reset_at_ = 0;
  std::uint64_t resets_ = 0;
  std::uint64_t tx_refused_ = 0;
  bool awaiting_host_ = false;
};

std::string describe_clock(const FirmwareRunOptions& o) {
  if (o.clock == ClockMode::real) return "real clock";
  char b[64];
  std::snprintf(b, sizeof b, "lockstep ts %g s", o.ts_s);
  return b;
}

}  // namespace

int run_firmware(const FirmwareRunOptions& options) {
  const AvrImage image = load_avr_image(options.image, options.elf);
  boost::asio::io_context io;
  std::unique_ptr<SerialTransport> transport;
  if (!options.in_process) {
    if (!options.rfc2217.empty()) {
      transport = make_rfc2217_transport(io, options.rfc2217, options.baud, "hilbench firmware " + options.plant);
    } else if (!options.attach.empty()) {
      transport = make_tty_transport(io, options.attach, options.baud);
    } else {
      transport = make_pty_transport(io, options.link, options.baud);
    }
  }
  Simulation sim(options, image, transport.get());

  std::atomic<bool> stop{false};
  if (transport) {
    transport->start({[&](std::int64_t t) { sim.events().push({HostEvent::Kind::opened, t, {}}); },
                      [&](std::int64_t t) { sim.events().push({HostEvent::Kind::closed, t, {}}); },
                      [&](std::span<const std::uint8_t> bytes, std::int64_t t) {
                        sim.events().push({HostEvent::Kind::bytes, t, {bytes.begin(), bytes.end()}});
                      }});
  }
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });

  std::cout << "ready " << (transport ? transport->describe() : "in-process " + options.plant + " device") << " (firmware " << options.image.filename().string() << ", " << options.mcu << " "
            << options.frequency_hz / 1e6 << " MHz, role " << (options.role == FirmwareRole::device ? "device" : "controller")
            << (options.role == FirmwareRole::device ? ", plant " + options.plant : std::string()) << ", " << describe_clock(options)
            << (options.gdb.empty() ? std::string() : ", gdb " + sim.gdb_address() + (options.gdb_wait ? " halted until a debugger continues" : ""))
            << (options.vcd.empty() ? std::string() : ", vcd " + options.vcd) << ")" << std::endl;

  std::string failure;
  std::thread worker([&] {
    try {
      sim.run(stop);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    io.stop();
  });
  io.run();
  stop = true;
  sim.events().wake();
  worker.join();
  if (transport) transport->stop();
  std::cout << "stopped " << sim.stats().dump() << std::endl;
  if (!failure.empty()) throw std::runtime_error(failure);
  return 0;
}

}  // namespace hilbench
