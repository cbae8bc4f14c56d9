// --attach: an existing serial device (a USB-UART adapter wired to a real board, a socat or simavr pty).
// Opening is not observable from this side, so the MCU boots once at start; if the device goes away it
// is reopened every half second.
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <atomic>
#include <chrono>
#include <mutex>

#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>

#include "core/config_error.hpp"
#include "core/termios_speed.hpp"
#include "realtime/realtime_thread.hpp"
#include "serial_transport.hpp"
#include "stream_read_loop.hpp"

namespace hilbench {

namespace {

class TtyTransport final : public SerialTransport {
 public:
  TtyTransport(boost::asio::io_context& io, std::string device, long baud)
      : device_(std::move(device)), baud_(baud), descriptor_(io), retry_(io), hold_(io.get_executor()) {
    if (!open_device()) throw ConfigError("--attach " + device_ + ": " + std::strerror(errno));
  }
  ~TtyTransport() override { stop(); }

  void start(TransportHandlers handlers) override {
    handlers_ = std::move(handlers);
    handlers_.opened(monotonic_ns());
    read_more();
  }

  std::size_t write(std::span<const std::uint8_t> bytes) override {
    std::lock_guard lock(mutex_);
    if (!connected_ || stopped_) return 0;
    const ssize_t n = ::write(descriptor_.native_handle(), bytes.data(), bytes.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  [[nodiscard]] bool connected() const override { return connected_; }
  [[nodiscard]] std::string describe() const override { return device_ + " -> " + device_; }
  [[nodiscard]] bool sees_open() const override { return false; }
  void hold_reading_until(std::int64_t mono_ns) override { hold_.until(mono_ns); }

  void stop() override {
    std::lock_guard lock(mutex_);
    if (stopped_) return;
    stopped_ = true;
    connected_ = false;
    boost::system::error_code ignored;
    retry_.cancel();
    hold_.stop();
    descriptor_.cancel(ignored);
    descriptor_.close(ignored);
  }

 private:
  bool open_device() {
    const int fd = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) return false;
    if (!isatty(fd) || !configure_raw(fd, baud_)) {
      const int saved = errno;
      ::close(fd);
      errno = saved == 0 ? ENOTTY : saved;
      return false;
    }
    tcflush(fd, TCIOFLUSH);
    descriptor_.assign(fd);
    connected_ = true;
    return true;
  }

  void read_more() {
    read_until_end(
        descriptor_, buffer_, stopped_, hold_, [this](std::span<const std::uint8_t> bytes, std::int64_t now) { handlers_.received(bytes, now); },
        [this](std::int64_t now) {
          {
            std::lock_guard lock(mutex_);
            connected_ = false;
            boost::system::error_code ignored;
            descriptor_.close(ignored);
          }
          handlers_.closed(now);
          reopen_later();
        });
  }

  void reopen_later() {
    retry_.expires_after(std::chrono::milliseconds(500));
    retry_.async_wait([this](const boost::system::error_code& ec) {
      if (ec || stopped_) return;
      bool ok = false;
      {
        std::lock_guard lock(mutex_);
        ok = open_device();
      }
      if (!ok) return reopen_later();
      handlers_.opened(monotonic_ns());
      read_more();
    });
  }

  std::string device_;
  long baud_;
  boost::asio::posix::stream_descriptor descriptor_;
  boost::asio::steady_timer retry_;
  ReadHold hold_;
  TransportHandlers handlers_;
  std::array<std::uint8_t, 4096> buffer_{};
  std::mutex mutex_;
  std::atomic<bool> connected_{false};
  bool stopped_ = false;
};

}  // namespace

std::unique_ptr<SerialTransport> make_tty_transport(boost::asio::io_context& io, const std::string& device, long baud) {
  return std::make_unique<TtyTransport>(io, device, baud);
}

}  // namespace hilbench
