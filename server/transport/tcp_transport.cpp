// --tcp HOST:PORT and --rfc2217 HOST:PORT: the device's UART to one TCP client at a time.
//   --tcp      the raw byte stream (ser2net raw mode; pyserial "socket://HOST:PORT"); a connection counts as
//              opening the port (the MCU resets, as with DTR).
//   --rfc2217  Telnet with COM-PORT-OPTION (RFC 2217; pyserial "rfc2217://HOST:PORT"): the client sets the
//              line speed and the modem lines as on a local port, and DTR raised resets the MCU
//              (rfc2217_server.hpp has every rule).
// A second client while one is connected is accepted and closed at once, so it fails fast instead of hanging.
#include <sys/socket.h>

#include <array>
#include <atomic>
#include <iostream>
#include <mutex>

#include <boost/asio/ip/tcp.hpp>

#include "core/config_error.hpp"
#include "host_port.hpp"
#include "realtime/realtime_thread.hpp"
#include "rfc2217_server.hpp"
#include "serial_transport.hpp"
#include "stream_read_loop.hpp"

namespace hilbench {

namespace {

using boost::asio::ip::tcp;

// Bytes of Telnet answers kept for a client whose socket buffer is full; beyond this it is not reading at all.
constexpr std::size_t kMaxPending = 16 * 1024;
// Protocol warnings printed per connection; the rest are only counted.
constexpr int kMaxWarningsPerConnection = 10;

class TcpTransport final : public SerialTransport {
 public:
  TcpTransport(boost::asio::io_context& io, const std::string& host_port, std::string option,
               std::unique_ptr<Rfc2217Server> rfc2217)
      : option_(std::move(option)), acceptor_(io), client_(io), hold_(io.get_executor()), rfc2217_(std::move(rfc2217)) {
    listen_on(acceptor_, parse_host_port(host_port, option_), option_, 4);
  }
  ~TcpTransport() override { stop(); }

  void start(TransportHandlers handlers) override {
    handlers_ = std::move(handlers);
    accept_next();
  }

  std::size_t write(std::span<const std::uint8_t> bytes) override {
    std::lock_guard lock(mutex_);
    if (!connected_ || stopped_ || (rfc2217_ && rfc2217_->suspended())) return 0;
    if (!flush_pending()) return 0;
    if (!rfc2217_) return send_some(bytes);
    // Telnet doubles 0xFF. A send cut between the two halves of a doubled 0xFF keeps the second for the
    // next write, so the stream never carries a lone IAC; the byte counts as accepted.
    escaped_.clear();
    telnet::escape_into(bytes, escaped_);
    const std::size_t sent = send_some(escaped_);
    std::size_t data = 0, at = 0;
    while (at < sent) {
      const bool doubled = bytes[data] == telnet::kIac;
      if (doubled && at + 1 == sent) pending_.push_back(telnet::kIac);
      at += doubled ? 2 : 1;
      ++data;
    }
    return data;
  }
  [[nodiscard]] bool connected() const override { return connected_; }
  [[nodiscard]] std::optional<long> host_baud() const override {
    std::lock_guard lock(mutex_);
    return rfc2217_ && connected_ ? rfc2217_->host_baud() : std::nullopt;
  }
  [[nodiscard]] std::string describe() const override {
    const auto ep = acceptor_.local_endpoint();
    return std::string(rfc2217_ ? "rfc2217" : "socket") + "://" + ep.address().to_string() + ":" +
           std::to_string(ep.port()) + (rfc2217_ ? " -> rfc2217" : " -> tcp");
  }
  [[nodiscard]] bool sees_open() const override { return true; }
  void hold_reading_until(std::int64_t mono_ns) override { hold_.until(mono_ns); }
  // pyserial's rfc2217 open() raises DTR, then RTS, then purges both ways, emptying its own input in
  // between; its open is complete at the second purge (host_ready).
  [[nodiscard]] bool open_seen_before_host_is_ready() const override { return rfc2217_ != nullptr; }
  // pyserial waits up to 3 s for each answer of its open.
  [[nodiscard]] std::chrono::milliseconds open_settle_timeout() const override { return std::chrono::milliseconds(3000); }
  [[nodiscard]] nlohmann::json stats() const override {
    std::lock_guard lock(mutex_);
    if (!rfc2217_) return nullptr;
    nlohmann::json j = rfc2217_->stats();
    j["replies_dropped"] = replies_dropped_;
    j["warnings_not_printed"] = warnings_not_printed_;
    return j;
  }

  void stop() override {
    std::lock_guard lock(mutex_);
    if (stopped_) return;
    stopped_ = true;
    connected_ = false;
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    client_.close(ignored);
    hold_.stop();
  }

 private:
  // Non-blocking send of as much as the socket takes; the count sent.
  std::size_t send_some(std::span<const std::uint8_t> bytes) {
    if (bytes.empty()) return 0;
    const ssize_t n = ::send(client_.native_handle(), bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }

  // Sends what earlier sends left; true when nothing is left.
  bool flush_pending() {
    if (pending_.empty()) return true;
    const std::size_t n = send_some(pending_);
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
    return pending_.empty();
  }

  // Telnet answers go out before any later data; a client that reads nothing for long loses them (counted).
  void send_reply(const std::vector<std::uint8_t>& reply) {
    if (reply.empty()) return;
    std::lock_guard lock(mutex_);
    if (!connected_ || stopped_) return;
    if (pending_.size() + reply.size() > kMaxPending) {
      ++replies_dropped_;
      return;
    }
    pending_.insert(pending_.end(), reply.begin(), reply.end());
    flush_pending();
  }

  void warn(const std::vector<std::string>& warnings) {
    for (const auto& w : warnings) {
      if (warnings_printed_ < kMaxWarningsPerConnection) {
        ++warnings_printed_;
        std::cerr << "hilbench serve: " << option_ << " client: " << w << "\n";
      } else {
        ++warnings_not_printed_;
      }
    }
  }

  void accept_next() {
    acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
      if (stopped_ || ec == boost::asio::error::operation_aborted) return;
      if (!ec) {
        if (connected_) {
          boost::system::error_code ignored;
          socket.close(ignored);  // one client at a time
        } else {
          std::vector<std::uint8_t> greeting;
          {
            std::lock_guard lock(mutex_);
            client_ = std::move(socket);
            client_.set_option(tcp::no_delay(true));
            connected_ = true;
            pending_.clear();
            warnings_printed_ = 0;
            if (rfc2217_) greeting = rfc2217_->greeting();
          }
          send_reply(greeting);
          // A raw connection is the port opening; over RFC 2217 that is DTR raised.
          if (!rfc2217_) handlers_.opened(monotonic_ns());
          read_more();
        }
      }
      accept_next();
    });
  }

  void received(std::span<const std::uint8_t> bytes, std::int64_t now) {
    if (!rfc2217_) return handlers_.received(bytes, now);
    Rfc2217Inbound in;
    {
      std::lock_guard lock(mutex_);
      rfc2217_->receive(bytes, in);
    }
    send_reply(in.reply);
    warn(in.warnings);
    // A read with both a DTR edge and data: the reset first (a client raises DTR in its open, before it
    // writes data).
    if (in.dtr_rose) handlers_.opened(now);
    if (!in.data.empty()) handlers_.received(in.data, now);
    if (in.host_ready && handlers_.host_ready) handlers_.host_ready(now);
  }

  void read_more() {
    read_until_end(
        client_, buffer_, stopped_, hold_, [this](std::span<const std::uint8_t> bytes, std::int64_t now) { received(bytes, now); },
        [this](std::int64_t now) {
          std::vector<std::string> last_words;
          {
            std::lock_guard lock(mutex_);
            connected_ = false;
            boost::system::error_code ignored;
            client_.close(ignored);
            if (rfc2217_) last_words = rfc2217_->disconnected();
          }
          warn(last_words);
          handlers_.closed(now);
        });
  }

  std::string option_;
  tcp::acceptor acceptor_;
  tcp::socket client_;
  ReadHold hold_;
  std::unique_ptr<Rfc2217Server> rfc2217_;  // null: raw
  TransportHandlers handlers_;
  std::array<std::uint8_t, 4096> buffer_{};
  mutable std::mutex mutex_;
  std::atomic<bool> connected_{false};
  bool stopped_ = false;
  std::vector<std::uint8_t> pending_;  // bytes a send left over (Telnet answers, half a doubled 0xFF)
  std::vector<std::uint8_t> escaped_;
  std::uint64_t replies_dropped_ = 0, warnings_not_printed_ = 0;
  int warnings_printed_ = 0;
};

}  // namespace

std::unique_ptr<SerialTransport> make_tcp_transport(boost::asio::io_context& io, const std::string& host_port) {
  return std::make_unique<TcpTransport>(io, host_port, "--tcp", nullptr);
}

std::unique_ptr<SerialTransport> make_rfc2217_transport(boost::asio::io_context& io, const std::string& host_port,
                                                        long device_baud, const std::string& signature) {
  return std::make_unique<TcpTransport>(io, host_port, "--rfc2217", std::make_unique<Rfc2217Server>(device_baud, signature));
}

}  // namespace hilbench
