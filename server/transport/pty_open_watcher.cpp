#include "pty_open_watcher.hpp"

#include <cerrno>
#include <cstring>
#include <unistd.h>
#include <mutex>
#include <system_error>

#include "realtime/realtime_thread.hpp"

namespace hilbench {

std::shared_ptr<PtyOpenWatcher> PtyOpenWatcher::of(boost::asio::io_context& io) {
  // One per io_context while it is in use; the map holds weak references only.
  static std::mutex mutex;
  static std::map<boost::asio::io_context*, std::weak_ptr<PtyOpenWatcher>> watchers;
  std::lock_guard lock(mutex);
  std::erase_if(watchers, [](const auto& entry) { return entry.second.expired(); });
  if (auto existing = watchers[&io].lock()) return existing;
  auto made = std::make_shared<PtyOpenWatcher>(io);
  watchers[&io] = made;
  return made;
}

PtyOpenWatcher::PtyOpenWatcher(boost::asio::io_context& io) : notify_(io) {
  const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot create an inotify instance to watch the ptys");
  notify_.assign(fd);
}

PtyOpenWatcher::~PtyOpenWatcher() {
  boost::system::error_code ignored;
  notify_.cancel(ignored);
  notify_.close(ignored);
}

int PtyOpenWatcher::add(const std::string& path, Handler handler) {
  const int watch = inotify_add_watch(notify_.native_handle(), path.c_str(), IN_OPEN | IN_CLOSE_WRITE | IN_CLOSE_NOWRITE);
  if (watch < 0) throw std::system_error(errno, std::generic_category(), "cannot watch " + path + " with inotify");
  handlers_[watch] = std::move(handler);
  if (!reading_) read_events();
  return watch;
}

void PtyOpenWatcher::remove(int watch) {
  if (handlers_.erase(watch) > 0) (void)inotify_rm_watch(notify_.native_handle(), watch);
}

void PtyOpenWatcher::read_events() {
  reading_ = true;
  // Waits, then reads in the handler (not async_read_some, whose read the reactor may do long before
  // the handler runs): events are never held read but not yet handed on, so take_pending() keeps their
  // order. The handler holds the watcher alive while a wait is pending; transports remove their watches
  // first.
  notify_.async_wait(boost::asio::posix::stream_descriptor::wait_read, [self = shared_from_this()](const boost::system::error_code& ec) {
    self->reading_ = false;
    if (ec) return;
    self->take_pending();
    if (!self->handlers_.empty()) self->read_events();
  });
}

void PtyOpenWatcher::take_pending() {
  while (true) {
    const ssize_t n = ::read(notify_.native_handle(), events_.data(), events_.size());  // IN_NONBLOCK
    if (n <= 0) return;  // EAGAIN: nothing more queued
    const std::int64_t now = monotonic_ns();
    for (std::size_t at = 0; at + sizeof(inotify_event) <= static_cast<std::size_t>(n);) {
      inotify_event event{};
      std::memcpy(&event, events_.data() + at, sizeof event);
      at += sizeof(inotify_event) + event.len;
      const auto it = handlers_.find(event.wd);
      if (it != handlers_.end()) {
        const Handler handler = it->second;  // a copy: the handler may remove its own watch
        handler(event.mask, now);
      }
    }
  }
}

}  // namespace hilbench
