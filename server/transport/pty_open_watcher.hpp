#pragma once
// Who opens and closes each pty slave, for every pty transport on one io_context through ONE inotify
// instance: a lab serves hundreds of seats, and Linux allows a user 128 inotify instances by default
// (fs.inotify.max_user_instances) but thousands of watches on one.
#include <sys/inotify.h>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

namespace hilbench {

class PtyOpenWatcher : public std::enable_shared_from_this<PtyOpenWatcher> {
 public:
  // mask: the inotify event (IN_OPEN, IN_CLOSE_WRITE, IN_CLOSE_NOWRITE); now: CLOCK_MONOTONIC ns.
  using Handler = std::function<void(std::uint32_t mask, std::int64_t now)>;

  // The watcher of this io_context, made on first use and shared while any transport holds it.
  [[nodiscard]] static std::shared_ptr<PtyOpenWatcher> of(boost::asio::io_context& io);
  explicit PtyOpenWatcher(boost::asio::io_context& io);
  ~PtyOpenWatcher();
  PtyOpenWatcher(const PtyOpenWatcher&) = delete;
  PtyOpenWatcher& operator=(const PtyOpenWatcher&) = delete;

  // Watches `path`; returns the watch to remove. std::system_error when inotify refuses.
  [[nodiscard]] int add(const std::string& path, Handler handler);
  void remove(int watch);
  // Hands on, now, every open and close the kernel has queued: a transport calls it before reading a
  // host's bytes, so that a host's open is handled before the bytes it wrote after it.
  void take_pending();

 private:
  void read_events();

  boost::asio::posix::stream_descriptor notify_;
  std::map<int, Handler> handlers_;
  std::array<char, 8192> events_{};
  bool reading_ = false;
};

}  // namespace hilbench
