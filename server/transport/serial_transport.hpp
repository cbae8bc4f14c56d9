#pragma once
// Where the device's UART bytes go: a pty we create (the default), an existing tty (--attach), or one
// TCP client at a time (--tcp, like ser2net raw mode; --rfc2217, Telnet with COM-PORT-OPTION). Reads run on the Boost.Asio io_context; write()
// may be called from the real-time thread and never blocks.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

namespace hilbench {

struct TransportHandlers {
  std::function<void(std::int64_t mono_ns)> opened;   // a host connected (pty slave opened, TCP accept)
  std::function<void(std::int64_t mono_ns)> closed;   // the host went away
  // Bytes from the host, timestamped (CLOCK_MONOTONIC) as soon as the read completed.
  std::function<void(std::span<const std::uint8_t>, std::int64_t mono_ns)> received;
  // The host has finished opening (RFC 2217: its last purge after raising DTR), where the transport can tell;
  // see open_seen_before_host_is_ready().
  std::function<void(std::int64_t mono_ns)> host_ready = {};
};

class SerialTransport {
 public:
  virtual ~SerialTransport() = default;
  virtual void start(TransportHandlers handlers) = 0;
  // Non-blocking; returns how many bytes the host side accepted (0 when no host is connected).
  virtual std::size_t write(std::span<const std::uint8_t> bytes) = 0;
  [[nodiscard]] virtual bool connected() const = 0;
  // The speed the host set on its end, where that is observable (a pty).
  [[nodiscard]] virtual std::optional<long> host_baud() const { return std::nullopt; }
  // "<link> -> <slave>", "socket://127.0.0.1:5000", ... for the ready line.
  [[nodiscard]] virtual std::string describe() const = 0;
  // How long the OS takes to hand a host's write to hilbench (measured at start where possible), so the
  // modelled wire can start when the host wrote rather than when hilbench noticed.
  [[nodiscard]] virtual std::int64_t delivery_latency_ns() const { return 0; }
  // Whether opening the port is observable (and so can reset the MCU, like DTR).
  [[nodiscard]] virtual bool sees_open() const = 0;
  // Whether the open is seen before the host has finished opening: on a pty the open event arrives
  // when the host's open(2) returns, and pyserial then still configures the port and flushes its input
  // (tcflush) at the end of its open(). Bytes written in that window are lost to the host.
  [[nodiscard]] virtual bool open_seen_before_host_is_ready() const { return false; }
  // How long such a host may take to finish opening when it gives no host_ready.
  [[nodiscard]] virtual std::chrono::milliseconds open_settle_timeout() const { return std::chrono::milliseconds(100); }
  // The receiver takes no more bytes before mono_ns (CLOCK_MONOTONIC): the next read waits until then,
  // and meanwhile the OS's buffer holds the host back (stream_read_loop.hpp). Called from `received`.
  virtual void hold_reading_until(std::int64_t mono_ns) { (void)mono_ns; }
  // The transport's own counters for the stopped line (null: none).
  [[nodiscard]] virtual nlohmann::json stats() const { return nullptr; }
  virtual void stop() = 0;
};

[[nodiscard]] std::unique_ptr<SerialTransport> make_pty_transport(boost::asio::io_context& io, const std::string& link, long baud);
[[nodiscard]] std::unique_ptr<SerialTransport> make_tty_transport(boost::asio::io_context& io, const std::string& device, long baud);
[[nodiscard]] std::unique_ptr<SerialTransport> make_tcp_transport(boost::asio::io_context& io, const std::string& host_port);
// device_baud answers a client's speed request before it has set one; signature answers SIGNATURE.
[[nodiscard]] std::unique_ptr<SerialTransport> make_rfc2217_transport(boost::asio::io_context& io, const std::string& host_port,
                                                                      long device_baud, const std::string& signature);

}  // namespace hilbench
