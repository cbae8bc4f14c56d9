#pragma once
// The emulated MCU: reset and boot sequence, the UART ring buffers and wire timing, the main loop that
// acts when a whole command is buffered, micros(). Transport- and clock-agnostic: callers hand it bytes
// with bench times and collect the bytes it sends with their release times; a real-time thread (real
// clock) or the caller at once (lockstep) delivers them.
//
// Eager but causal: a loop iteration is computed as soon as the bytes it needs are known. Every later
// host byte lands at least one byte-time after them, so nothing a host does afterwards can change that
// iteration; the plant is advanced only to the iteration's own instants.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/jitter_spec.hpp"
#include "device_firmware.hpp"
#include "engine_input.hpp"
#include "mcu_trace.hpp"
#include "faults/fault_set.hpp"
#include "packet_record.hpp"
#include "protocol/packet_codec.hpp"
#include "protocol/packet_layout.hpp"
#include "uart_lines.hpp"

namespace hilbench {

// The MCU's serial port and main loop, from the device file's "uart" section (alike for every firmware).
struct UartConfig {
  int rx_buffer_size = 64;      // HardwareSerial's ring buffers
  int tx_buffer_size = 64;
  double loop_period_us = 8.0;  // one pass of loop(): a command landing just after a poll waits for the next
};

struct EngineOptions {
  bool reset_on_open = true;
  double boot_ms = 2000.0;
  std::uint32_t micros_start_us = 0;  // micros() when setup() starts (to test the 32-bit wrap)
  // Delay from a command's last byte to loop() noticing it: uniform over one loop period unless overridden.
  JitterSpec poll_delay = JitterSpec::uniform(0.0, 8.0);
  std::uint64_t seed = 1;
  long baud = 250000;
  double lockstep_ts_s = 0.0;         // > 0: lockstep, the host sends a command every ts seconds
  UartConfig uart;
};

struct McuCounters {
  std::uint64_t resets = 0;
  std::uint64_t packets_built = 0;
  std::uint64_t commands = 0;
  std::uint64_t nonfinite_commands = 0;   // NaN or ±Inf received
  std::uint64_t rx_bytes = 0;
  std::uint64_t rx_dropped_overflow = 0;  // arrived while the 64-byte ring buffer was full
  std::uint64_t rx_discarded_boot = 0;    // arrived before Serial.begin, or drained by it
  std::uint64_t rx_discarded_reset = 0;   // still buffered when the MCU was reset
  std::uint64_t tx_lost_reset = 0;        // scheduled but not yet on the wire at a reset
  std::uint64_t framing_suspect = 0;      // commands that did not start on a 4-byte boundary of a host write
  std::uint64_t plant_clamps = 0;         // a step asked for a plant time already passed (diagnostic)
};

class McuEngine final : private McuPorts {
 public:
  McuEngine(const ProtocolSpec& protocol, std::unique_ptr<DeviceFirmware> firmware, PlantSimulator& plant,
            const EngineOptions& options);

  // Power applied (--no-reset-on-open boots once) or DTR from a host opening the port.
  void power_on(BenchNs t);
  void host_opened(BenchNs t);
  void host_closed(BenchNs t);
  void reset(BenchNs t);

  // Real clock: bytes read from the transport at `seen_wall`; the host's write (the start of the wire)
  // is estimated at `wire_start`. Lockstep: arrival times follow the host period.
  void receive(std::span<const std::uint8_t> bytes, BenchNs wire_start, BenchNs seen_wall);
  void receive_lockstep(std::span<const std::uint8_t> bytes, BenchNs seen_wall);

  // Runs every boot step and loop iteration due up to t.
  void run_until(BenchNs t);
  // Lockstep with a host that only listens (a device that takes no commands runs its own loop): with no
  // host bytes to pace it, the host's sample instants are the clock; the loop runs up to t.
  void listen_until(BenchNs t);
  [[nodiscard]] std::optional<BenchNs> next_event_time() const;
  // Bytes scheduled for the host since the last call, in release order.
  [[nodiscard]] std::vector<ScheduledByte> take_scheduled();

  void set_baud(long baud);
  void set_faults(const FaultSet* faults) { faults_ = faults; }
  // Every input from now on is also handed to `sink` (a packet record's journal); nullptr: none.
  void set_input_sink(EngineInputSink* sink) { input_sink_ = sink; }
  // An edit of the device from outside the wire at bench time t, for the journal (the caller applies it).
  void journal_edit(nlohmann::json edit, BenchNs t);
  // The largest time run_until has been asked to reach (see engine_input.hpp).
  [[nodiscard]] BenchNs horizon() const { return horizon_; }
  // --vcd: the engine reports its plant reads, wire bytes and I²C windows (null: none).
  void set_trace(McuTrace* trace) { trace_ = trace; }
  [[nodiscard]] long baud() const { return baud_; }
  [[nodiscard]] BenchNs byte_time() const { return byte_time_; }
  // When the last host byte received so far completes its stop bit on the modelled RX wire.
  [[nodiscard]] BenchNs rx_wire_free_at() const { return rx_.wire_free_at; }
  [[nodiscard]] bool lockstep() const { return options_.lockstep_ts_s > 0.0; }
  // Whether a host opening the port resets this MCU: the board resets on DTR (an Uno; a native-USB 32U4
  // does not) and the user did not turn it off.
  [[nodiscard]] bool resets_on_host_open() const { return options_.reset_on_open && firmware_->resets_on_host_open(); }
  [[nodiscard]] BenchNs lockstep_time() const { return sim_now_; }
  [[nodiscard]] bool booted() const { return serial_open_; }
  [[nodiscard]] const McuCounters& counters() const { return counters_; }
  [[nodiscard]] const DeviceFirmware& firmware() const { return *firmware_; }
  [[nodiscard]] DeviceFirmware& firmware() { return *firmware_; }
  [[nodiscard]] const std::vector<std::string>& record_columns() const { return record_columns_; }
  [[nodiscard]] const PacketLayout& telemetry_layout() const { return telemetry_layout_; }
  [[nodiscard]] std::size_t rx_available() const { return rx_.available(); }
  [[nodiscard]] std::vector<std::uint8_t> last_command() const { return last_command_; }
  [[nodiscard]] const std::vector<std::uint8_t>& last_telemetry() const { return last_telemetry_; }

 private:
  // McuPorts
  PlantSimulator& plant_at(BenchNs t) override;
  [[nodiscard]] std::uint32_t micros(BenchNs t) const override;
  RandomSource& rng() override { return rng_; }
  [[nodiscard]] const FaultSet& faults() const override;
  BenchNs serial_write(std::span<const std::uint8_t> bytes, BenchNs t) override;

  void journal(EngineInput::Kind kind, BenchNs t, std::span<const std::uint8_t> bytes = {}, BenchNs seen_wall = 0, long baud = 0);
  void power_on_now(BenchNs t);
  void reset_now(BenchNs t);

  struct Event {
    enum class Kind { setup_step, serial_begin, loop_cycle, tick } kind;
    std::size_t step = 0;
  };
  void schedule(BenchNs at, Event event);
  void run_event(BenchNs at, const Event& event);
  void deliver(const RxByte& byte);
  void maybe_schedule_cycle();
  void run_cycle(BenchNs t_poll, bool boot_packet);
  BenchNs transmit(std::span<const std::uint8_t> bytes, BenchNs t);  // tx_.write, traced

  PacketLayout telemetry_layout_;
  std::size_t command_size_;
  std::vector<std::uint8_t> banner_;
  std::unique_ptr<DeviceFirmware> firmware_;
  PlantSimulator& plant_;
  EngineOptions options_;
  RandomSource rng_;
  JitterSpec poll_delay_;
  const FaultSet* faults_ = nullptr;
  EngineInputSink* input_sink_ = nullptr;
  BenchNs horizon_ = 0;
  McuTrace* trace_ = nullptr;
  LiveSpec live_poll_delay_{Fault::loop_jitter};
  long baud_;
  BenchNs byte_time_;
  RxLine rx_;
  TxLine tx_;
  std::vector<SetupStep> setup_steps_;
  std::vector<std::string> record_columns_;
  PacketBuffer telemetry_;
  PacketBuffer command_;  // decodes received commands for the counters

  std::multimap<BenchNs, Event> events_;  // ordered by time, FIFO among equal times
  std::vector<ScheduledByte> scheduled_;
  McuCounters counters_;
  BenchNs sim_now_ = 0;            // latest instant the engine has acted at
  BenchNs sketch_start_ = 0;       // micros() counts from here
  BenchNs mcu_free_at_ = 0;        // end of the current loop iteration
  bool serial_open_ = false;       // Serial.begin has run since the last reset
  bool powered_ = false;
  bool cycle_scheduled_ = false;
  std::uint64_t lockstep_bytes_ = 0;  // bytes since Serial.begin (lockstep arrival times)
  BenchNs lockstep_origin_ = 0;
  BenchNs lockstep_horizon_ = 0;   // lockstep: ticks run up to the latest host byte's arrival
  std::uint64_t chunk_serial_ = 0;
  std::vector<std::uint8_t> last_command_;
  std::vector<std::uint8_t> last_telemetry_;
  std::vector<RxByte> taken_;
  std::uint64_t packet_index_ = 0;
};

}  // namespace hilbench
