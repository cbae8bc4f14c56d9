#include "mcu_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "faults/fault_set.hpp"

namespace hilbench {

McuEngine::McuEngine(const ProtocolSpec& protocol, std::unique_ptr<DeviceFirmware> firmware, PlantSimulator& plant,
                     const EngineOptions& options)
    : telemetry_layout_(protocol.telemetry),
      command_size_(protocol.command.size()),
      banner_(protocol.banner.begin(), protocol.banner.end()),
      firmware_(std::move(firmware)),
      plant_(plant),
      options_(options),
      rng_(options.seed),
      poll_delay_(options.poll_delay),
      baud_(options.baud),
      byte_time_(byte_time_ns(options.baud)),
      rx_(static_cast<std::size_t>(options.uart.rx_buffer_size)),
      tx_(static_cast<std::size_t>(options.uart.tx_buffer_size)),
      record_columns_(firmware_->record_columns()),
      telemetry_(protocol.telemetry),
      command_(protocol.command) {
  tx_.set_byte_time(byte_time_);
}

const char* engine_input_name(EngineInput::Kind kind) {
  switch (kind) {
    case EngineInput::Kind::power_on: return "power_on";
    case EngineInput::Kind::host_opened: return "open";
    case EngineInput::Kind::host_closed: return "close";
    case EngineInput::Kind::reset: return "reset";
    case EngineInput::Kind::receive: return "rx";
    case EngineInput::Kind::receive_lockstep: return "rx_lockstep";
    case EngineInput::Kind::listen_until: return "listen";
    case EngineInput::Kind::set_baud: return "baud";
    case EngineInput::Kind::edit: return "edit";
  }
  return "?";
}

void McuEngine::journal(EngineInput::Kind kind, BenchNs t, std::span<const std::uint8_t> bytes, BenchNs seen_wall, long baud) {
  if (input_sink_ == nullptr) return;
  EngineInput in;
  in.kind = kind;
  in.t = t;
  in.horizon = horizon_;
  in.bytes.assign(bytes.begin(), bytes.end());
  in.seen_wall = seen_wall;
  in.baud = baud;
  input_sink_->input(in);
}

void McuEngine::journal_edit(nlohmann::json edit, BenchNs t) {
  if (input_sink_ == nullptr) return;
  EngineInput in;
  in.kind = EngineInput::Kind::edit;
  in.t = t;
  in.horizon = horizon_;
  in.edit = std::move(edit);
  input_sink_->input(in);
}

void McuEngine::set_baud(long baud) {
  if (baud <= 0 || baud == baud_) return;
  journal(EngineInput::Kind::set_baud, sim_now_, {}, 0, baud);
  baud_ = baud;
  byte_time_ = byte_time_ns(baud);
  tx_.set_byte_time(byte_time_);
}

PlantSimulator& McuEngine::plant_at(BenchNs t) {
  const double seconds = to_seconds(t);
  if (seconds < plant_.time()) {
    ++counters_.plant_clamps;
  } else {
    plant_.advance_to(seconds);
  }
  if (trace_) trace_->plant_at(t, plant_);
  return plant_;
}

std::uint32_t McuEngine::micros(BenchNs t) const {
  // 16 MHz AVR: Timer0 overflow counting gives micros() in steps of 4 µs, wrapping at 2^32.
  const BenchNs elapsed_us = std::max<BenchNs>(0, (t - sketch_start_) / kNsPerUs);
  const std::uint64_t value = static_cast<std::uint64_t>(options_.micros_start_us) + static_cast<std::uint64_t>(elapsed_us);
  return static_cast<std::uint32_t>(value & 0xFFFFFFFFull) & ~std::uint32_t{3};
}

void McuEngine::schedule(BenchNs at, Event event) { events_.emplace(at, event); }

std::optional<BenchNs> McuEngine::next_event_time() const {
  if (events_.empty()) return std::nullopt;
  return events_.begin()->first;
}

void McuEngine::power_on(BenchNs t) {
  journal(EngineInput::Kind::power_on, t);
  power_on_now(t);
}

void McuEngine::power_on_now(BenchNs t) {
  powered_ = true;
  reset_now(t);
}

void McuEngine::host_opened(BenchNs t) {
  journal(EngineInput::Kind::host_opened, t);
  // A new host: the last one's bytes still on the modelled wire are not its own (the transport drops
  // what it had not read, as a port's close does); its first byte may land at once.
  rx_.wire_free_at = std::min(rx_.wire_free_at, t);
  // The USB-serial bridge pulses DTR when a host opens the port; the Uno's auto-reset circuit turns
  // that into a reset. Without it (--no-reset-on-open) the MCU just keeps running.
  if ((options_.reset_on_open && firmware_->resets_on_host_open()) || !powered_) power_on_now(t);
}

void McuEngine::host_closed(BenchNs t) {
  journal(EngineInput::Kind::host_closed, t);
  run_until(t);
  // Nothing resets: the MCU keeps its buffers and keeps running, as the real board does.
}

void McuEngine::reset(BenchNs t) {
  journal(EngineInput::Kind::reset, t);
  reset_now(t);
}

void McuEngine::reset_now(BenchNs t) {
  // Finish what happened before the reset, then drop everything in flight.
  run_until(t);
  sim_now_ = std::max(sim_now_, t);
  ++counters_.resets;
  events_.clear();
  cycle_scheduled_ = false;
  counters_.rx_discarded_reset += rx_.clear();
  counters_.tx_lost_reset += static_cast<std::uint64_t>(std::count_if(
      scheduled_.begin(), scheduled_.end(), [&](const ScheduledByte& b) { return b.release > t; }));
  std::erase_if(scheduled_, [&](const ScheduledByte& b) { return b.release > t; });
  tx_.clear(t);
  serial_open_ = false;
  firmware_->reset(*this, t);

  // Boot timeline: bootloader, then setup() (calibration, beeps, ...), then Serial.begin. --boot-ms
  // scales the nominal timeline so tests can boot in milliseconds without skipping a step.
  const double nominal = static_cast<double>(firmware_->bootloader_duration() + firmware_->setup_duration());
  const double scale = nominal > 0 ? options_.boot_ms * 1e6 / nominal : 0.0;
  const auto scaled = [&](BenchNs d) { return static_cast<BenchNs>(std::llround(static_cast<double>(d) * scale)); };
  sketch_start_ = t + scaled(firmware_->bootloader_duration());
  setup_steps_ = firmware_->setup_steps();
  for (std::size_t i = 0; i < setup_steps_.size(); ++i) {
    schedule(sketch_start_ + scaled(setup_steps_[i].at), {Event::Kind::setup_step, i});
  }
  schedule(sketch_start_ + scaled(firmware_->setup_duration()), {Event::Kind::serial_begin, 0});
}

void McuEngine::run_until(BenchNs t) {
  horizon_ = std::max(horizon_, t);
  while (!events_.empty() && events_.begin()->first <= t) {
    // Lockstep has no clock but the host's bytes: a timed loop must not run ahead of them.
    if (lockstep() && events_.begin()->second.kind == Event::Kind::tick && events_.begin()->first > lockstep_horizon_) break;
    const auto node = events_.extract(events_.begin());
    sim_now_ = std::max(sim_now_, node.key());
    run_event(node.key(), node.mapped());
  }
}

void McuEngine::listen_until(BenchNs t) {
  journal(EngineInput::Kind::listen_until, t);
  lockstep_horizon_ = std::max(lockstep_horizon_, t);
  run_until(t);
}

void McuEngine::run_event(BenchNs at, const Event& event) {
  switch (event.kind) {
    case Event::Kind::setup_step:
      setup_steps_[event.step].run(*this, at);
      break;
    case Event::Kind::serial_begin: {
      // Serial.begin, then the sketch drains whatever arrived before, prints the banner and sends one
      // unsolicited packet.
      serial_open_ = true;
      counters_.rx_discarded_boot += rx_.clear();
      lockstep_bytes_ = 0;
      lockstep_origin_ = at;
      lockstep_horizon_ = at;
      BenchNs t = transmit(banner_, at);
      if (firmware_->sends_boot_packet()) {
        run_cycle(t, true);
      } else {
        mcu_free_at_ = t;
        sim_now_ = std::max(sim_now_, t);
      }
      if (const auto first = firmware_->first_tick(*this, mcu_free_at_)) schedule(*first, {Event::Kind::tick, 0});
      break;
    }
    case Event::Kind::tick: {
      const BenchNs start = std::max(at, mcu_free_at_);
      const auto next = firmware_->tick(*this, start);
      if (next) schedule(std::max(*next, start), {Event::Kind::tick, 0});
      break;
    }
    case Event::Kind::loop_cycle:
      cycle_scheduled_ = false;
      run_cycle(at, false);
      maybe_schedule_cycle();
      break;
  }
}

const FaultSet& McuEngine::faults() const {
  static const FaultSet none;
  return faults_ != nullptr ? *faults_ : none;
}

BenchNs McuEngine::serial_write(std::span<const std::uint8_t> bytes, BenchNs t) {
  const BenchNs returned = transmit(bytes, t);
  mcu_free_at_ = std::max(mcu_free_at_, returned);
  sim_now_ = std::max(sim_now_, returned);
  return returned;
}

void McuEngine::maybe_schedule_cycle() {
  // A device without a command layout never reads serial: its bytes only fill the RX buffer.
  if (command_size_ == 0) return;
  if (cycle_scheduled_ || !serial_open_ || rx_.available() < command_size_) return;
  const JitterSpec& delay = live_poll_delay_.get(faults(), poll_delay_);
  const BenchNs complete = rx_.peek(command_size_ - 1).arrival;
  const BenchNs poll = complete + from_us(delay.draw_us(rng_));
  schedule(std::max(poll, mcu_free_at_), {Event::Kind::loop_cycle, 0});
  cycle_scheduled_ = true;
}

void McuEngine::run_cycle(BenchNs t_poll, bool boot_packet) {
  CycleIo io;
  io.t = t_poll;
  io.boot_packet = boot_packet;
  io.telemetry = &telemetry_;
  std::vector<std::uint8_t> command(command_size_, 0);
  auto record = std::make_shared<PacketRecord>();
  if (!boot_packet) {
    taken_.clear();
    rx_.take(command_size_, taken_);
    for (std::size_t i = 0; i < taken_.size(); ++i) command[i] = taken_[i].value;
    ++counters_.commands;
    // A host writes whole commands; one that starts inside a write, or spans two, suggests a stray or
    // lost byte has shifted the framing (the firmware itself cannot know).
    if (taken_.front().chunk_offset % command_size_ != 0 || taken_.front().chunk != taken_.back().chunk) {
      ++counters_.framing_suspect;
    }
    command_.assign(command);
    for (std::size_t i = 0; i < command_.layout().fields().size(); ++i) {
      if (!std::isfinite(command_.get_number(i))) {
        ++counters_.nonfinite_commands;
        break;
      }
    }
    record->command = command;
    record->command_arrival_model = taken_.back().arrival;
    record->command_seen_wall = taken_.back().seen_wall;
    last_command_ = command;
  }
  io.command = command;
  telemetry_.clear();
  firmware_->cycle(*this, io);
  if (trace_ && io.i2c_end > io.i2c_begin) trace_->i2c_read(io.i2c_begin, io.i2c_end);

  mcu_free_at_ = transmit(telemetry_.bytes(), io.t);
  sim_now_ = std::max(sim_now_, mcu_free_at_);
  record->index = packet_index_++;
  record->boot_packet = boot_packet;
  record->firmware_values = std::move(io.record_values);
  record->telemetry.assign(telemetry_.bytes().begin(), telemetry_.bytes().end());
  record->reply_done_model = scheduled_.back().release;
  if (boot_packet) record->command_arrival_model = t_poll;
  scheduled_.back().completes = record;
  last_telemetry_ = record->telemetry;
  ++counters_.packets_built;
}

BenchNs McuEngine::transmit(std::span<const std::uint8_t> bytes, BenchNs t) {
  const std::size_t before = scheduled_.size();
  const BenchNs returned = tx_.write(bytes, t, scheduled_);
  if (trace_) {
    for (std::size_t i = before; i < scheduled_.size(); ++i) trace_->sent(scheduled_[i].release, scheduled_[i].value, byte_time_);
  }
  return returned;
}

void McuEngine::deliver(const RxByte& byte) {
  ++counters_.rx_bytes;
  if (trace_) trace_->received(byte.arrival, byte.value, byte_time_);
  // Steps due before this byte lands (a loop iteration that empties the buffer) happen first.
  run_until(byte.arrival);
  if (!serial_open_) {
    ++counters_.rx_discarded_boot;
    return;
  }
  if (!rx_.deliver(byte)) {
    ++counters_.rx_dropped_overflow;
    return;
  }
  maybe_schedule_cycle();
}

void McuEngine::receive(std::span<const std::uint8_t> bytes, BenchNs wire_start, BenchNs seen_wall) {
  journal(EngineInput::Kind::receive, wire_start, bytes, seen_wall);
  std::uint32_t offset = 0;
  ++chunk_serial_;
  for (const std::uint8_t b : bytes) {
    const BenchNs arrival = std::max(rx_.wire_free_at, wire_start) + byte_time_;
    rx_.wire_free_at = arrival;
    deliver({b, arrival, seen_wall, offset++, chunk_serial_});
  }
}

void McuEngine::receive_lockstep(std::span<const std::uint8_t> bytes, BenchNs seen_wall) {
  journal(EngineInput::Kind::receive_lockstep, 0, bytes, seen_wall);
  // The host is assumed to start command k (k = 1, 2, ...) exactly k·ts after the boot packet; bytes
  // are grouped by count, so the same byte stream always gets the same times however the OS chunks it.
  const BenchNs period = from_seconds(options_.lockstep_ts_s);
  const std::size_t group_size = std::max<std::size_t>(command_size_, 1);
  for (const std::uint8_t b : bytes) {
    const std::uint64_t group = lockstep_bytes_ / group_size;
    const std::uint64_t within = lockstep_bytes_ % group_size;
    ++lockstep_bytes_;
    const BenchNs start = lockstep_origin_ + static_cast<BenchNs>(group + 1) * period;
    const BenchNs arrival = std::max(rx_.wire_free_at, start + static_cast<BenchNs>(within) * byte_time_) + byte_time_;
    rx_.wire_free_at = arrival;
    if (serial_open_) lockstep_horizon_ = std::max(lockstep_horizon_, arrival);
    deliver({b, arrival, seen_wall, static_cast<std::uint32_t>(within), group});
  }
  run_until(std::numeric_limits<BenchNs>::max());
}

std::vector<ScheduledByte> McuEngine::take_scheduled() {
  std::vector<ScheduledByte> out;
  out.swap(scheduled_);
  return out;
}

}  // namespace hilbench
