#include "serve_session.hpp"

#include <boost/asio/post.hpp>
#include <chrono>
#include <limits>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "mcu/device_firmware.hpp"
#include "realtime/realtime_thread.hpp"

namespace hilbench {

namespace {

DeviceOptions device_options(const ServeOptions& o) {
  DeviceOptions d = o.device;
  d.lockstep_ts_s = o.clock == ClockMode::lockstep ? o.ts_s : 0.0;
  return d;
}

// The control requests' envelope: the session's token, and in a lab the teacher's as well.
ControlDispatcher session_dispatcher(const ServeOptions& o, ControlDispatcher::Handler handler) {
  if (o.teacher_token.empty()) return ControlDispatcher(o.control_token, std::move(handler));
  return ControlDispatcher(
      [own = o.control_token, teacher = o.teacher_token](const nlohmann::json&, const std::string* token) -> std::string {
        if (token == nullptr) return "refused: missing token";
        return *token == teacher || (!own.empty() && *token == own) ? "" : "refused: wrong token";
      },
      true, std::move(handler));
}

}  // namespace

ServeSession::ServeSession(boost::asio::io_context& io, const ServeOptions& options) : ServeSession(io, options, nullptr) {}

ServeSession::ServeSession(boost::asio::io_context& io, const ServeOptions& options, std::unique_ptr<SerialTransport> transport)
    : io_(io),
      options_(options),
      clock_(make_bench_clock(options.clock, monotonic_ns(), options.pacing, options.shared_release)),
      event_timer_(io),
      open_settle_timer_(io),
      dispatcher_(session_dispatcher(options, [this](const nlohmann::json& request) { return control(request); })) {
  device_ = build_device(load_device_spec(options.plant), device_options(options), options.record, clock_->record_timebase());
  line_ = std::make_unique<HostLine>(device_->engine(), options.device.baud_auto);
  wire_ = std::make_unique<WireFaults>(device_->faults(), options.device.seed);
  trace_ = make_serve_trace(options, *device_);
  if (options_.link.empty()) options_.link = "./" + device_->plant_name() + ".tty";

  const long baud = device_->engine().baud();
  if (transport) {
    transport_ = std::move(transport);
  } else if (!options.attach.empty()) {
    transport_ = make_tty_transport(io_, options.attach, baud);
  } else if (!options.tcp.empty()) {
    transport_ = make_tcp_transport(io_, options.tcp);
  } else if (!options.rfc2217.empty()) {
    transport_ = make_rfc2217_transport(io_, options.rfc2217, baud, "hilbench " + device_->plant_name());
  } else {
    transport_ = make_pty_transport(io_, options_.link, baud);
  }
  if (!options.control.empty()) control_ = std::make_unique<ControlServer>(io_, options.control, dispatcher_);
  if (!options.http.empty()) {
    // The page's actions go through the control channel's dispatcher: one envelope, one handler.
    http_ = std::make_unique<DashboardServer>(
        io_, DashboardOptions{options.http, options.control_token, options.teacher_token, options.http_rate_hz},
        DashboardHooks{[this] { return dashboard_info(); }, [this] { return dashboard_frame(); },
                       [this](nlohmann::json request) { return dispatcher_.respond(std::move(request)); }});
  }
}

ServeSession::~ServeSession() { stop(); }

std::string ServeSession::start() {
  clock_->start({[this](std::span<const std::uint8_t> bytes) { return transport_->write(bytes); },
                 [this](const std::shared_ptr<PacketRecord>& r, std::int64_t at, bool delivered) { on_packet_done(r, at, delivered); },
                 [this](std::function<void()> work) { boost::asio::post(io_, std::move(work)); }},
                options_.realtime);
  {
    std::lock_guard lock(mutex_);
    // The board is powered (USB) before any host opens it; it boots now and resets on each open.
    device_->engine().power_on(clock_->power_on_time());
    pump();
  }
  transport_->start({[this](std::int64_t t) { on_opened(t); }, [this](std::int64_t t) { on_closed(t); },
                     [this](std::span<const std::uint8_t> b, std::int64_t t) { on_received(b, t); },
                     [this](std::int64_t) {
                       std::lock_guard lock(mutex_);
                       apply_pending_open();
                     }});
  const long baud = device_->engine().baud();
  return "ready " + transport_->describe() + " (" + device_->plant_name() + ", " + (line_->follows_host() ? "auto, " : "") +
         std::to_string(baud) + " baud)" + (http_ ? " http " + http_->endpoint() : "") + (control_ ? " control " + control_->endpoint() : "");
}

void ServeSession::stop() {
  if (stopped_) return;
  stopped_ = true;
  event_timer_.cancel();
  if (control_) control_->stop();
  if (http_) http_->stop();
  if (transport_) transport_->stop();
  clock_->stop();
  // Rows the release thread handed over but the loop has not written yet: write them now, so that the
  // record has every packet sent before the signal.
  io_.restart();
  io_.poll();
}

nlohmann::json ServeSession::stats_json() {
  std::lock_guard lock(mutex_);
  const McuEngine& engine = device_->engine();
  const McuCounters& c = engine.counters();
  PacketRecorder* recorder = device_->recorder();
  nlohmann::json j = {{"packets_sent", packets_sent_.load()},
                      {"packets_built", c.packets_built},
                      {"record_rows", recorder ? recorder->rows() : 0},
                      {"resets", c.resets},
                      {"commands", c.commands},
                      {"nonfinite_commands", c.nonfinite_commands},
                      {"rx_bytes", c.rx_bytes},
                      {"rx_dropped_overflow", c.rx_dropped_overflow},
                      {"rx_discarded_boot", c.rx_discarded_boot},
                      {"rx_discarded_reset", c.rx_discarded_reset},
                      {"tx_lost_reset", c.tx_lost_reset},
                      {"tx_refused_by_host", clock_->bytes_refused()},
                      {"host_held_back", host_held_back_},
                      {"framing_suspect", c.framing_suspect},
                      {"rx_buffered", engine.rx_available()},
                      {"baud", engine.baud()},
                      {"delivery_latency_us", static_cast<double>(transport_->delivery_latency_ns()) * 1e-3}};
  j["faults_active"] = device_->faults().to_json();
  j["wire_dropped"] = wire_->dropped();
  j["wire_corrupted"] = wire_->corrupted();
  j["baud_garbled_bytes"] = line_->garbled_bytes();
  const auto mismatch = line_->mismatched_host_baud();
  j["host_baud_mismatch"] = mismatch ? nlohmann::json(*mismatch) : nlohmann::json(nullptr);
  if (auto t = transport_->stats(); !t.is_null()) j["transport"] = std::move(t);
  if (control_ || http_) {
    j["control_requests"] = dispatcher_.requests();
    j["control_refused"] = dispatcher_.refused();
    j["control_errors"] = dispatcher_.errors();
  }
  if (http_) j["dashboard"] = http_->stats();
  if (trace_) trace_->add_stats(j);
  clock_->add_stats(j);
  return j;
}

double ServeSession::plant_now_s() {
  // In real-clock mode the engine may already have integrated a little ahead (a reply being computed);
  // an edit then takes effect from there. In lockstep "now" is simulated time.
  PlantSimulator& plant = device_->plant();
  const double now = to_seconds(edit_present_ ? *edit_present_ : clock_->present(device_->engine()));
  if (now > plant.time()) plant.advance_to(now);
  return plant.time();
}

nlohmann::json ServeSession::state() {
  const double t = plant_now_s();
  const PlantSimulator& plant = device_->plant();
  const McuEngine& engine = device_->engine();
  const PlantModel& model = plant.model();
  nlohmann::json p = {{"t_s", t}};
  const auto named = [](std::span<const SignalSpec> specs, std::span<const double> values) {
    nlohmann::json out = nlohmann::json::object();
    for (std::size_t i = 0; i < specs.size() && i < values.size(); ++i) out[specs[i].name] = values[i];
    return out;
  };
  p["states"] = named(model.state_specs(), plant.state());
  p["inputs"] = named(model.input_specs(), plant.inputs());
  p["disturbances"] = named(model.disturbance_specs(), plant.disturbances());
  const std::vector<double> outputs = plant.outputs();
  p["outputs"] = named(model.output_specs(), outputs);
  p["mode"] = std::vector<int>(plant.mode().begin(), plant.mode().end());
  p["held"] = plant.held();
  nlohmann::json events = nlohmann::json::object();
  for (std::size_t i = 0; i < model.guard_specs().size(); ++i) events[model.guard_specs()[i].name] = plant.event_counts()[i];
  p["events"] = events;
  p["params"] = model.parameters().to_json();

  nlohmann::json mcu = {{"booted", engine.booted()}, {"last_command_hex", hex(engine.last_command())}, {"firmware", engine.firmware().state_json()}};
  if (!engine.last_telemetry().empty()) {
    PacketBuffer telemetry(engine.telemetry_layout());
    telemetry.assign(engine.last_telemetry());
    mcu["last_telemetry"] = telemetry.to_json();
  }
  // Whether a host has the port open, as the server has seen it (a pty's opens and closes arrive
  // through inotify, a moment after the host's own call).
  return {{"plant", p}, {"mcu", mcu}, {"device", device_->describe()}, {"host_connected", host_connected_.load()}, {"counters", stats_json()}};
}

nlohmann::json ServeSession::control(const nlohmann::json& request) {
  std::lock_guard lock(mutex_);
  McuEngine& engine = device_->engine();
  // The request's present, read once: the edit happens there, and the journal says so, so that a rerun
  // (which has no wall) makes it at the same instant.
  const BenchNs present = clock_->present(engine);
  edit_present_ = present;
  struct Done {
    std::optional<BenchNs>& present;
    ~Done() { present.reset(); }
  } done{edit_present_};
  nlohmann::json reply = run_control_command(request, *this);
  // A look changes nothing; every other accepted request is an input of the device. (A reset and a
  // garbage burst also reach the engine as its own inputs; a rerun does not repeat those.)
  if (request.at("cmd") != "state" && request.at("cmd") != "reset_timing") engine.journal_edit({{"control", request}}, present);
  return reply;
}

void ServeSession::place_plant(std::span<const double> x) {
  std::lock_guard lock(mutex_);
  device_->plant().edit_state(x);
  device_->engine().journal_edit({{"state", std::vector<double>(x.begin(), x.end())}}, clock_->present(device_->engine()));
}

BenchNs ServeSession::reset_mcu() {
  const BenchNs t = clock_->present(device_->engine());
  clock_->drop_after(t);
  device_->engine().reset(t);
  pump();
  return t;
}

void ServeSession::inject_garbage(std::size_t count) {
  const std::vector<std::uint8_t> junk = wire_->garbage(count);
  clock_->receive(device_->engine(), junk, monotonic_ns(), 0);
  pump();
}

void ServeSession::on_opened(std::int64_t mono) {
  std::lock_guard lock(mutex_);
  host_connected_ = true;
  if (clock_->lockstep() && transport_->open_seen_before_host_is_ready()) {
    // In lockstep the boot takes no wall time, so the banner would be written the instant the open is
    // seen, while pyserial is still inside open() and about to flush its input: the banner would be lost,
    // which a real 2 s boot never risks. So the open is handled once the host has had the port open for
    // a moment, or at once when its first bytes or its close arrive. Wall time only: the simulated time
    // and the bytes are the same either way.
    pending_open_mono_ = mono;
    open_settle_timer_.expires_after(transport_->open_settle_timeout());
    open_settle_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      std::lock_guard settle_lock(mutex_);
      apply_pending_open();
    });
    return;
  }
  handle_open(mono);
}

void ServeSession::apply_pending_open() {
  if (!pending_open_mono_) return;
  const std::int64_t mono = *pending_open_mono_;
  pending_open_mono_.reset();
  handle_open(mono);
}

void ServeSession::handle_open(std::int64_t mono) {
  McuEngine& engine = device_->engine();
  const BenchNs t = clock_->event_time(engine, mono);
  // A host open resets the MCU (DTR) unless told not to or the board has native USB: only then are the
  // bytes still queued for the wire lost — all of them: those the reset at t cancels, and those due
  // before t that a late release thread has not written yet, which left before the host's open and so
  // never reach it (a new host's first byte is its banner's).
  if (transport_->sees_open()) {
    if (engine.resets_on_host_open()) clock_->drop_after(std::numeric_limits<BenchNs>::min());
    engine.host_opened(t);
  }
  // On the real clock, pumped once the transport has finished the open: a pty takes the new host's
  // bytes only after the open handler has dropped the old ones, and a banner pumped now could be due
  // before that. (In lockstep nothing is released late: the bytes are written now, as callers expect.)
  if (clock_->lockstep()) return pump();
  boost::asio::post(io_, [this] {
    std::lock_guard lock(mutex_);
    if (!stopped_) pump();
  });
}

void ServeSession::on_closed(std::int64_t mono) {
  std::lock_guard lock(mutex_);
  host_connected_ = false;
  apply_pending_open();  // an open that closed before it settled still reset the MCU
  McuEngine& engine = device_->engine();
  engine.host_closed(clock_->event_time(engine, mono));
  pump();
}

void ServeSession::on_received(std::span<const std::uint8_t> raw, std::int64_t mono) {
  std::lock_guard lock(mutex_);
  apply_pending_open();  // the host's bytes come after its open
  line_->observe(transport_->host_baud());
  // A host at the wrong speed: what the device's UART decodes from one host write; the wire faults act on that.
  const std::vector<std::uint8_t> bytes = wire_->inbound(line_->inbound(raw));
  clock_->receive(device_->engine(), bytes, mono, transport_->delivery_latency_ns());
  // A host writing faster than the wire: the rest waits in the OS's buffer until the wire has carried
  // this (the host's write blocks, as on a real port), instead of the device being computed ahead.
  if (const auto until = clock_->hold_host_until(device_->engine())) {
    ++host_held_back_;
    transport_->hold_reading_until(*until);
  }
  pump();
}

void ServeSession::listen_until(std::int64_t t) {
  std::lock_guard lock(mutex_);
  device_->engine().listen_until(t);
  pump();
}

void ServeSession::wire_out(std::vector<ScheduledByte>& bytes) {
  line_->outbound(bytes);
  wire_->outbound(bytes);
}

void ServeSession::pump() {
  line_->observe(transport_->host_baud());  // a host may change its speed at any time without reopening
  const auto wake = clock_->pump(device_->engine(), [this](std::vector<ScheduledByte>& bytes) { wire_out(bytes); });
  if (wake) arm_timer(*wake);
}

void ServeSession::arm_timer(BenchNs wake_bench) {
  const auto wake = std::chrono::steady_clock::time_point(std::chrono::nanoseconds(clock_->epoch_ns() + wake_bench));
  event_timer_.expires_at(wake);
  event_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    std::lock_guard lock(mutex_);
    pump();
  });
}

void ServeSession::on_packet_done(const std::shared_ptr<PacketRecord>& record, std::int64_t actual_ns, bool delivered) {
  record->reply_done_wall = actual_ns;
  if (delivered) ++packets_sent_;
  if (PacketRecorder* recorder = device_->recorder()) recorder->write(*record, delivered);
}

}  // namespace hilbench
