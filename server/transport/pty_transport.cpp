// The default transport: a new pseudo-terminal in raw mode with a symlink to its slave. Hosts opening
// and closing the slave are observed with inotify on the slave's device node (IN_OPEN / IN_CLOSE_*),
// which catches even a close immediately followed by a reopen: each open resets the MCU like a USB
// Arduino's DTR line. (The master's hang-up condition alone misses a quick reopen.)
#include <fcntl.h>
#include <poll.h>
#include <sys/inotify.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <vector>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <cstring>
#include <mutex>
#include <optional>
#include <system_error>

#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>

#include "core/config_error.hpp"
#include "core/termios_speed.hpp"
#include "realtime/realtime_thread.hpp"
#include "serial_transport.hpp"
#include "pty_open_watcher.hpp"
#include "stream_read_loop.hpp"

namespace hilbench {

namespace {

namespace fs = std::filesystem;

class PtyTransport final : public SerialTransport {
 public:
  PtyTransport(boost::asio::io_context& io, std::string link, long baud)
      : link_(std::move(link)), descriptor_(io), watch_(io), hold_(io.get_executor()), watcher_(PtyOpenWatcher::of(io)) {
    const int fd = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0 || grantpt(fd) != 0 || unlockpt(fd) != 0) {
      if (fd >= 0) ::close(fd);
      throw std::system_error(errno, std::generic_category(), "cannot create a pseudo-terminal");
    }
    descriptor_.assign(fd);
    slave_ = ptsname(fd);
    // Raw, 8N1, at the device's baud, so a host that does not configure the port (cat, a C program)
    // sees exactly the bytes sent, with no echo and no CR/LF translation.
    if (!configure_raw(fd, baud)) throw std::system_error(errno, std::generic_category(), "cannot configure " + slave_);
    delivery_latency_ns_ = measure_delivery_latency();
    slave_fd_ = ::open(slave_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    // Watched before the link exists, so that no host can open it unseen: a host may open the link
    // as soon as it appears, before start() (a script polling for the file, a tap started after its
    // ready line). Events are handled from start() on.
    watch_id_ = watcher_->add(slave_, [this](std::uint32_t mask, std::int64_t now) { on_event(mask, now); });
    make_link();
  }

  ~PtyTransport() override { stop(); }

  void start(TransportHandlers handlers) override {
    handlers_ = std::move(handlers);
    started_ = true;
    if (opens_ > 0) host_arrived(opened_before_start_);  // a host that came before start()
  }

  std::size_t write(std::span<const std::uint8_t> bytes) override {
    std::lock_guard lock(write_mutex_);
    if (!connected_ || stopped_) return 0;
    const ssize_t n = ::write(descriptor_.native_handle(), bytes.data(), bytes.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;  // EAGAIN: the host is not reading; the bytes are lost
  }

  [[nodiscard]] bool connected() const override { return connected_; }
  [[nodiscard]] std::optional<long> host_baud() const override {
    return read_line_speed(const_cast<boost::asio::posix::stream_descriptor&>(descriptor_).native_handle());
  }
  [[nodiscard]] std::string describe() const override { return link_ + " -> " + slave_; }
  [[nodiscard]] bool sees_open() const override { return true; }
  [[nodiscard]] bool open_seen_before_host_is_ready() const override { return true; }
  [[nodiscard]] std::int64_t delivery_latency_ns() const override { return delivery_latency_ns_; }
  void hold_reading_until(std::int64_t mono_ns) override { hold_.until(mono_ns); }

  void stop() override {
    {
      std::lock_guard lock(write_mutex_);
      if (stopped_) return;
      stopped_ = true;
      connected_ = false;
    }
    boost::system::error_code ignored;
    watch_.cancel();
    hold_.stop();
    if (watch_id_ >= 0) watcher_->remove(watch_id_);
    watch_id_ = -1;
    descriptor_.cancel(ignored);
    descriptor_.close(ignored);
    if (slave_fd_ >= 0) ::close(slave_fd_);
    slave_fd_ = -1;
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(link_, ec))) fs::remove(link_, ec);
  }

 private:
  // Median time from a write on the slave to the master being readable by a poll()-ing reader: the part
  // of every command's delay that is the OS's, not the wire's. Measured before anyone can open the link
  // (and before the inotify watch, so these opens are not taken for a host).
  std::int64_t measure_delivery_latency() {
    const int slave = ::open(slave_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (slave < 0) return 0;
    const int master = descriptor_.native_handle();
    std::vector<std::int64_t> samples;
    for (int i = 0; i < 41; ++i) {
      const std::uint8_t probe = 0x55;
      const std::int64_t t0 = monotonic_ns();
      if (::write(slave, &probe, 1) != 1) break;
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 100) != 1) break;
      std::uint8_t sink = 0;
      while (::read(master, &sink, 1) == 1) {
      }
      samples.push_back(monotonic_ns() - t0);
      ::usleep(200);
    }
    ::close(slave);
    tcflush(master, TCIOFLUSH);
    if (samples.empty()) return 0;
    std::nth_element(samples.begin(), samples.begin() + static_cast<long>(samples.size() / 2), samples.end());
    return samples[samples.size() / 2];
  }

  void make_link() {
    std::error_code ec;
    const auto status = fs::symlink_status(link_, ec);
    if (fs::exists(status) || fs::is_symlink(status)) {
      // A stale link from an earlier run is replaced; anything else is the user's file.
      if (!fs::is_symlink(status)) throw ConfigError("--link " + link_ + ": exists and is not a symlink; not replacing it");
      fs::remove(link_, ec);
    }
    fs::create_symlink(slave_, link_, ec);
    if (ec) throw ConfigError("--link " + link_ + ": cannot create symlink: " + ec.message());
  }

  void on_event(std::uint32_t mask, std::int64_t now) {
    if (stopped_) return;
    if (!started_) {
      if ((mask & IN_OPEN) != 0 && opens_++ == 0) opened_before_start_ = now;
      if ((mask & (IN_CLOSE_WRITE | IN_CLOSE_NOWRITE)) != 0 && opens_ > 0) --opens_;
      return;
    }
    if ((mask & IN_OPEN) != 0) {
      if (opens_++ == 0) host_arrived(now);
    } else if ((mask & (IN_CLOSE_WRITE | IN_CLOSE_NOWRITE)) != 0 && opens_ > 0) {
      if (--opens_ == 0) host_left(now);
    }
  }

  void host_arrived(std::int64_t now) {
    // Stale bytes written while nobody listened must not reach the new host, and the last host's bytes
    // still unread (held back, or not read yet) are not the new host's.
    tcflush(descriptor_.native_handle(), TCIOFLUSH);
    // And the slave's input queue once more: bytes written just before the last host's close can still
    // be in the kernel's flip buffer when host_left flushes, and reach the line discipline after it (the
    // pty's worker moves them later; under load, milliseconds later).
    if (slave_fd_ >= 0) tcflush(slave_fd_, TCIFLUSH);
    hold_.release();
    // The open first: the MCU's reset drops what it had still to send, and waits for a batch being
    // written (ByteReleaser::drop_after); only then may bytes reach the new host. (The session pumps
    // the reset's first bytes after this returns, so none is refused for coming too soon.)
    handlers_.opened(now);
    {
      std::lock_guard lock(write_mutex_);
      connected_ = true;
    }
    if (!reading_) read_more();
  }

  void host_left(std::int64_t now) {
    {
      std::lock_guard lock(write_mutex_);
      connected_ = false;
    }
    // What the device sent and the host never read waits in the slave's input queue, which outlives the
    // host's close (the pty lives as long as our master) and which a tcflush of the master does not
    // reach: the next host would read it before its banner. A real port's buffers go with its last close.
    if (slave_fd_ >= 0) tcflush(slave_fd_, TCIFLUSH);
    handlers_.closed(now);
  }

  void read_more() {
    reading_ = true;
    read_until_end(
        descriptor_, buffer_, stopped_, hold_, [this](std::span<const std::uint8_t> bytes, std::int64_t now) { handlers_.received(bytes, now); },
        [this](std::int64_t) {
          // EIO: no process holds the slave (only when our own descriptor of it could not be opened).
          // Reads resume when inotify reports the next open (reading a hung-up master would return EIO
          // at once, forever); if a host is already back, shortly.
          reading_ = false;
          if (!connected_) return;
          watch_.expires_after(std::chrono::milliseconds(1));
          watch_.async_wait([this](const boost::system::error_code& e) {
            if (!e && !stopped_ && !reading_) read_more();
          });
        },
        // A host's open (a reset) is handled before the bytes it wrote after opening: the kernel has
        // queued the open's inotify event by the time those bytes can be read.
        [this] { watcher_->take_pending(); });
  }

  std::string link_;
  std::string slave_;
  boost::asio::posix::stream_descriptor descriptor_;
  boost::asio::steady_timer watch_;
  ReadHold hold_;
  std::shared_ptr<PtyOpenWatcher> watcher_;  // the io_context's one inotify instance
  int watch_id_ = -1;
  bool started_ = false;
  std::int64_t opened_before_start_ = 0;
  int opens_ = 0;  // open file descriptions of the slave held by other processes
  // Our own descriptor of the slave, opened before the watch (so its open is not a host's) and held
  // while we serve: the only way to empty the slave's input queue when a host leaves (host_left). With
  // it the master never reads EIO between hosts.
  int slave_fd_ = -1;
  std::int64_t delivery_latency_ns_ = 0;
  bool reading_ = false;
  TransportHandlers handlers_;
  std::array<std::uint8_t, 4096> buffer_{};
  std::mutex write_mutex_;
  std::atomic<bool> connected_{false};
  bool stopped_ = false;
};

}  // namespace

std::unique_ptr<SerialTransport> make_pty_transport(boost::asio::io_context& io, const std::string& link, long baud) {
  return std::make_unique<PtyTransport>(io, link, baud);
}

}  // namespace hilbench
