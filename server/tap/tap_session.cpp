#include "tap_session.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <iostream>

#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>

#include "core/config_error.hpp"
#include "core/termios_speed.hpp"
#include "core/version.hpp"
#include "mcu/packet_recorder.hpp"
#include "realtime/realtime_thread.hpp"
#include "tap/packet_framer.hpp"
#include "transport/serial_transport.hpp"

namespace hilbench {

struct TapSession::Impl {
  Impl(const DeviceSpec& s, TapOptions o)
      : spec(s),
        options(std::move(o)),
        start_ns(monotonic_ns()),
        device(io),
        speed_timer(io),
        signals(io, SIGINT, SIGTERM),
        framer(spec.protocol, [this](PacketRecord&& r) { packet(std::move(r)); }) {
    if (!std::filesystem::exists(options.device_tty)) throw ConfigError("--device " + options.device_tty + ": no such device");
    host = make_pty_transport(io, options.link, options.fixed_baud.value_or(spec.protocol.baud));
    if (options.record) {
      nlohmann::json header = {{"source", "tap"},
                               {"hilbench", hilbench_version()},
                               {"revision", hilbench_revision()},
                               {"plant", spec.plant.name},
                               {"device", spec.device},
                               {"protocol", spec.protocol.name},
                               {"device_tty", options.device_tty},
                               {"baud", options.fixed_baud ? nlohmann::json(*options.fixed_baud) : nlohmann::json("auto")},
                               {"note", "recorded by hilbench tap from a device's serial line: no engine journal, so hilbench rerun "
                                        "cannot reproduce it; times are the tap's (host side)"}};
      recorder = std::make_unique<PacketRecorder>(*options.record, spec.protocol, std::vector<std::string>{}, start_ns, start_ns, header);
    }
  }

  BenchNs since_start(std::int64_t mono) const { return mono - start_ns; }

  void say(const std::string& line) { std::cerr << "hilbench tap: " << line << std::endl; }

  void packet(PacketRecord&& r) {
    ++stats_packets;
    if (recorder) recorder->write(r, true);
  }

  long wanted_baud() const { return options.fixed_baud.value_or(host->host_baud().value_or(spec.protocol.baud)); }

  void open_device() {
    const int fd = ::open(options.device_tty.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      vanish("cannot open " + options.device_tty + ": " + std::strerror(errno));
      return;
    }
    device_baud = wanted_baud();
    if (!configure_raw(fd, device_baud)) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      vanish("cannot set " + options.device_tty + " to raw 8N1 at " + std::to_string(device_baud) + " baud: " + why);
      return;
    }
    device.assign(fd);
    ++stats_opens;
    framer.device_reset();
    read_device();
  }

  void close_device() {
    if (!device.is_open()) return;
    boost::system::error_code ignored;
    device.cancel(ignored);
    device.close(ignored);  // the device's close: DTR drops on a USB-serial board, serve sees the host leave
    ++stats_closes;
  }

  void read_device() {
    device.async_read_some(boost::asio::buffer(from_device), [this](const boost::system::error_code& ec, std::size_t n) {
      if (ec == boost::asio::error::operation_aborted || stopping) return;
      const std::int64_t now = monotonic_ns();
      if (ec || n == 0) {
        vanish(options.device_tty + " went away (" + (ec ? ec.message() : std::string("end of file")) + ")");
        return;
      }
      const std::span<const std::uint8_t> bytes(from_device.data(), n);
      stats_device_bytes += n;
      const std::size_t taken = host->write(bytes);
      if (taken < n) stats_host_dropped += n - taken;  // the host is not reading (or has gone): as on the real line
      framer.from_device(bytes, since_start(now));
      read_device();
    });
  }

  void from_host(std::span<const std::uint8_t> bytes, std::int64_t now) {
    stats_host_bytes += bytes.size();
    check_speed();  // a speed change takes effect before the bytes sent at it
    framer.from_host(bytes, since_start(now));
    if (!device.is_open()) return;
    boost::system::error_code ec;
    boost::asio::write(device, boost::asio::buffer(bytes.data(), bytes.size()), ec);
    if (ec) vanish(options.device_tty + " went away on write (" + ec.message() + ")");
  }

  void check_speed() {
    if (!host->connected()) return;
    const std::optional<long> host_speed = host->host_baud();
    if (!host_speed || *host_speed == last_host_baud) return;
    last_host_baud = *host_speed;
    if (options.fixed_baud) {
      if (*host_speed != *options.fixed_baud) {
        ++stats_speed_mismatches;
        say("the host set " + std::to_string(*host_speed) + " baud, but the device takes only " + std::to_string(*options.fixed_baud) +
            " (--baud " + std::to_string(*options.fixed_baud) + "): between real UARTs every byte would be garbled; the bytes pass "
            "unchanged, at the device's speed");
      }
      return;
    }
    if (!device.is_open() || *host_speed == device_baud) return;
    if (!configure_raw(device.native_handle(), *host_speed) || read_line_speed(device.native_handle()).value_or(0) != *host_speed) {
      ++stats_speed_mismatches;
      say("the device " + options.device_tty + " cannot take the host's " + std::to_string(*host_speed) + " baud (" + std::strerror(errno) +
          "); it stays at " + std::to_string(device_baud));
      return;
    }
    device_baud = *host_speed;
    ++stats_baud_changes;
    say("host speed " + std::to_string(*host_speed) + " baud set on " + options.device_tty);
  }

  void poll_speed() {
    speed_timer.expires_after(std::chrono::milliseconds(10));
    speed_timer.async_wait([this](const boost::system::error_code& ec) {
      if (ec || stopping) return;
      check_speed();
      poll_speed();
    });
  }

  void vanish(const std::string& why) {
    if (stopping) return;
    say(why + " after " + std::to_string(stats_packets) + " packets; " +
        (recorder ? "the record " + options.record->string() + " has all " + std::to_string(recorder->rows()) + " of them" : std::string("no record")));
    device_vanished = true;
    stop();
  }

  void stop() {
    stopping = true;
    close_device();
    boost::system::error_code ignored;
    speed_timer.cancel();
    signals.cancel(ignored);
    host->stop();
    io.stop();
  }

  nlohmann::json stats() const {
    return {{"packets", stats_packets},
            {"rows", recorder ? nlohmann::json(recorder->rows()) : nlohmann::json(nullptr)},
            {"banners", framer.banners()},
            {"host_bytes", stats_host_bytes},
            {"device_bytes", stats_device_bytes},
            {"host_dropped_bytes", stats_host_dropped},
            {"unanswered_commands", framer.unanswered()},
            {"device_opens", stats_opens},
            {"device_closes", stats_closes},
            {"baud_changes", stats_baud_changes},
            {"speed_mismatches", stats_speed_mismatches},
            {"device_vanished", device_vanished}};
  }

  const DeviceSpec& spec;
  TapOptions options;
  std::int64_t start_ns;
  boost::asio::io_context io;
  std::unique_ptr<SerialTransport> host;
  boost::asio::posix::stream_descriptor device;
  boost::asio::steady_timer speed_timer;
  boost::asio::signal_set signals;
  std::unique_ptr<PacketRecorder> recorder;
  PacketFramer framer;
  std::array<std::uint8_t, 4096> from_device{};
  long device_baud = 0;
  long last_host_baud = 0;
  bool stopping = false, device_vanished = false;
  std::uint64_t stats_packets = 0, stats_host_bytes = 0, stats_device_bytes = 0, stats_host_dropped = 0;
  std::uint64_t stats_opens = 0, stats_closes = 0, stats_baud_changes = 0, stats_speed_mismatches = 0;
};

TapSession::TapSession(const DeviceSpec& spec, TapOptions options) : impl_(std::make_unique<Impl>(spec, std::move(options))) {}
TapSession::~TapSession() = default;

std::string TapSession::describe() const { return impl_->host->describe(); }

TapOutcome TapSession::run() {
  Impl& s = *impl_;
  s.signals.async_wait([&s](const boost::system::error_code& ec, int) {
    if (!ec) s.stop();
  });
  s.host->start({.opened =
                     [&s](std::int64_t) {
                       s.last_host_baud = 0;
                       s.open_device();
                     },
                 .closed = [&s](std::int64_t) { s.close_device(); },
                 .received = [&s](std::span<const std::uint8_t> bytes, std::int64_t now) { s.from_host(bytes, now); }});
  s.poll_speed();
  s.io.run();
  return {s.device_vanished ? 1 : 0, s.stats()};
}

}  // namespace hilbench
