// Fuzzes the serial RX path of every emulated device firmware: a host's bytes, in any split and with any
// pauses, at the device's line speed or another, through the real code serve runs.
//  - real clock: the MCU engine fed as the real clock's pump feeds it (McuEngine::receive with the host's
//    write time, run ahead by the look-ahead, the host's line decoding both ways at a mismatched speed),
//    with bench times taken from the input instead of the wall, so that a run is a function of its input;
//  - lockstep: a whole ServeSession (its host line, wire faults, lockstep clock, control reset) behind an
//    in-memory transport that reports the host's line speed as a pty does.
//
// Input: [plant] [flags] [host speed] then records [op] [gap] [len] [len bytes ...] until it ends:
//   plant       % 4: aeroshield, balboa-seed002 (balboa), balboa-seed002-firmware (balboa-text), furuta-seed000
//   flags       bit 0 lockstep, bit 1 --baud auto (the device follows the host), bit 2 a 0 ms boot (else 50 ms),
//               bits 4-7 the seed
//   host speed  0: the device's own; else kHostBauds[(b - 1) % size]
//   op % 8      0-4 the host writes the len bytes; 5 the host closes the port and opens it again; 6 the
//               MCU's reset line; 7 the host sets the line speed to kHostBauds[len % size] (no bytes follow)
//   op >> 3 & 3 the gap's unit before the op: gap × 50 µs × {1, 20, 400, 8000}
// A run is capped at 1 s of bench time, and the MCU boots in 50 ms (or none): the time of a run goes to
// integrating the plant over it, and the line's behaviour plays out within milliseconds.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <boost/asio/io_context.hpp>

#include "device/device.hpp"
#include "fuzz_support.hpp"
#include "serve/host_line.hpp"
#include "serve/serve_session.hpp"
#include "transport/serial_transport.hpp"

namespace hilbench {
namespace {

constexpr std::array<const char*, 4> kPlants = {"aeroshield", "balboa-seed002", "balboa-seed002-firmware", "furuta-seed000"};
constexpr std::array<long, 12> kHostBauds = {9600, 19200, 38400, 57600, 115200, 230400, 250000, 500000, 1000000, 2000000, 300, 74880};
constexpr BenchNs kMaxBenchNs = 1'000'000'000;
constexpr BenchNs kLookaheadNs = 1'000'000;  // serve's real clock runs the engine this far ahead of the wall

// The input, read front to back; missing bytes read as 0.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  [[nodiscard]] bool done() const { return at_ >= in_.size(); }
  std::uint8_t byte() { return done() ? 0 : in_[at_++]; }
  std::span<const std::uint8_t> bytes(std::size_t n) {
    const std::size_t take = std::min(n, in_.size() - std::min(at_, in_.size()));
    const auto out = in_.subspan(std::min(at_, in_.size()), take);
    at_ += take;
    return out;
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t at_ = 0;
};

struct Config {
  const char* plant = kPlants[0];
  bool lockstep = false;
  DeviceOptions device;
  std::optional<long> host_baud;  // nullopt: the device's own speed
};

Config read_config(Reader& in) {
  Config c;
  c.plant = kPlants[in.byte() % kPlants.size()];
  const std::uint8_t flags = in.byte();
  c.lockstep = (flags & 1) != 0;
  c.device.baud_auto = (flags & 2) != 0;
  c.device.boot_ms = (flags & 4) != 0 ? 0 : 50;
  c.device.seed = flags >> 4;
  if (const std::uint8_t b = in.byte(); b != 0) c.host_baud = kHostBauds[(b - 1) % kHostBauds.size()];
  return c;
}

BenchNs gap_ns(std::uint8_t op, std::uint8_t gap) {
  constexpr std::array<BenchNs, 4> unit = {50'000, 1'000'000, 20'000'000, 400'000'000};
  return static_cast<BenchNs>(gap) * unit[(op >> 3) & 3];
}

// Real clock, as RealClock::pump and ServeSession::on_received drive the engine, on the input's times.
void run_real_clock(const Config& c, Reader& in) {
  const auto device = build_device(load_device_spec(c.plant), c.device);
  McuEngine& engine = device->engine();
  HostLine line(engine, c.device.baud_auto);
  std::optional<long> host_baud = c.host_baud ? c.host_baud : std::optional<long>(engine.baud());
  BenchNs now = 0;
  const auto pump = [&] {
    line.observe(host_baud);
    engine.run_until(now + kLookaheadNs);
    std::vector<ScheduledByte> out = engine.take_scheduled();
    line.outbound(out);  // what the host's UART decodes of them
  };
  engine.power_on(0);  // the board is powered, then the host opens the port (a reset where the board has one)
  engine.host_opened(0);
  pump();
  while (!in.done()) {
    const std::uint8_t op = in.byte();
    now = std::min(kMaxBenchNs, now + gap_ns(op, in.byte()));
    const std::uint8_t len = in.byte();
    switch (op % 8) {
      case 5:
        engine.host_closed(now);
        engine.host_opened(now);
        break;
      case 6: engine.reset(now); break;
      case 7: host_baud = kHostBauds[len % kHostBauds.size()]; break;
      default: {
        const auto sent = in.bytes(len);
        line.observe(host_baud);
        const std::vector<std::uint8_t> decoded = line.inbound(sent);
        engine.receive(decoded, now, now);
        break;
      }
    }
    pump();
  }
  now = std::min(kMaxBenchNs, now + 1'000'000'000);
  pump();
}

// The host's end of an in-process line that, like a pty, reports the speed the host set.
class FuzzLine final : public SerialTransport {
 public:
  void start(TransportHandlers handlers) override { handlers_ = std::move(handlers); }
  std::size_t write(std::span<const std::uint8_t> bytes) override { return open_ ? bytes.size() : 0; }
  [[nodiscard]] bool connected() const override { return open_; }
  [[nodiscard]] std::optional<long> host_baud() const override { return baud_; }
  [[nodiscard]] std::string describe() const override { return "fuzz line"; }
  [[nodiscard]] bool sees_open() const override { return true; }
  void stop() override { open_ = false; }

  void open() {
    open_ = true;
    handlers_.opened(0);
  }
  void close() {
    open_ = false;
    handlers_.closed(0);
  }
  void send(std::span<const std::uint8_t> bytes) { handlers_.received(bytes, 0); }
  void set_baud(std::optional<long> baud) { baud_ = baud; }

 private:
  TransportHandlers handlers_;
  bool open_ = false;
  std::optional<long> baud_;
};

void run_lockstep(const Config& c, Reader& in) {
  ServeOptions options;
  options.plant = c.plant;
  options.device = c.device;
  options.clock = ClockMode::lockstep;
  options.realtime = false;
  boost::asio::io_context io;
  auto transport = std::make_unique<FuzzLine>();
  FuzzLine& host = *transport;
  ServeSession session(io, options, std::move(transport));
  host.set_baud(c.host_baud ? *c.host_baud : session.engine().baud());
  (void)session.start();
  host.open();
  const bool listens = !session.device().spec().takes_commands();
  BenchNs t = session.engine().lockstep_time();
  while (!in.done()) {
    const std::uint8_t op = in.byte();
    const BenchNs gap = gap_ns(op, in.byte());
    const std::uint8_t len = in.byte();
    if (listens && t < kMaxBenchNs) {
      t = std::min(kMaxBenchNs, std::max(t, session.engine().lockstep_time()) + gap);
      session.listen_until(t);
    }
    switch (op % 8) {
      case 5:
        host.close();
        host.open();
        break;
      case 6: (void)session.control({{"cmd", "reset"}}); break;
      case 7: host.set_baud(kHostBauds[len % kHostBauds.size()]); break;
      default: host.send(in.bytes(len)); break;
    }
  }
  session.stop();
}

}  // namespace
}  // namespace hilbench

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  Reader in(fuzz::bytes(data, size));
  const Config c = read_config(in);
  fuzz::refused_cleanly_or_ran("serial rx", [&] {
    if (c.lockstep) {
      run_lockstep(c, in);
    } else {
      run_real_clock(c, in);
    }
  });
  return 0;
}
