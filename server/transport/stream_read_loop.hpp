#pragma once
// The read loop every transport runs on its Boost.Asio stream: one wait for data always pending, each
// chunk handed on with the CLOCK_MONOTONIC time it was read (the start of the modelled wire), and one
// call of `ended` on end of stream or an error. Cancellation (stop) ends it silently.
//
// Between two reads the receiver may hold the loop (ReadHold, SerialTransport::hold_reading_until): a
// host writing faster than the modelled wire carries its bytes is then held back by the OS's own buffer
// (the pty's, the socket's) and its write blocks, as a real serial port's does, instead of the server
// taking in without bound what the wire would need minutes to carry.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <span>

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/error.hpp>
#include <boost/asio/steady_timer.hpp>

#include "realtime/realtime_thread.hpp"

namespace hilbench {

// A pause of one transport's read loop until a CLOCK_MONOTONIC instant, asked for by the receiver.
class ReadHold {
 public:
  explicit ReadHold(const boost::asio::any_io_executor& executor) : timer_(executor) {}
  // The next read waits until mono_ns (a later request extends the hold).
  void until(std::int64_t mono_ns) { until_ns_ = std::max(until_ns_, mono_ns); }
  // Reads resume now (a new host: what held the last one back no longer applies).
  void release() {
    until_ns_ = 0;
    if (waiting_) timer_.cancel();
  }
  void stop() { release(); }
  // If a hold is asked for, waits for it and then calls `next` (also when released or stopped: `next`
  // checks for the stop); false when there is none, and the caller reads on at once.
  template <class Next>
  bool wait_then(Next next) {
    if (until_ns_ <= monotonic_ns()) {
      until_ns_ = 0;
      return false;
    }
    // steady_clock is CLOCK_MONOTONIC (libstdc++ on Linux), the clock of monotonic_ns().
    timer_.expires_at(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(until_ns_)));
    until_ns_ = 0;
    waiting_ = true;
    timer_.async_wait([this, next = std::move(next)](const boost::system::error_code&) mutable {
      waiting_ = false;
      next();
    });
    return true;
  }

 private:
  boost::asio::steady_timer timer_;
  std::int64_t until_ns_ = 0;
  bool waiting_ = false;
};

// Waits until the stream is readable and reads in the handler, rather than async_read_some, whose read
// may be done by the reactor before the handlers of events that came earlier have run: the bytes are
// taken from the OS in order with the transport's other handlers (a pty host's open flushes the last
// host's unread bytes, and no read done before that flush may hand them on after it).
// `before_read` runs in the handler just before each read (a pty hands on the opens queued by then).
template <class Stream, class Buffer, class Received, class Ended, class BeforeRead = void (*)()>
void read_until_end(Stream& stream, Buffer& buffer, const bool& stopped, ReadHold& hold, Received received, Ended ended,
                    BeforeRead before_read = [] {}) {
  if (!stream.non_blocking()) {
    boost::system::error_code ignored;
    stream.non_blocking(true, ignored);  // a read finding nothing (flushed meanwhile) waits again, never blocks
  }
  stream.async_wait(Stream::wait_read, [&stream, &buffer, &stopped, &hold, received, ended, before_read](const boost::system::error_code& wait_ec) mutable {
    if (stopped || wait_ec == boost::asio::error::operation_aborted) return;
    boost::system::error_code ec = wait_ec;
    std::size_t n = 0;
    if (!ec) {
      before_read();
      if (stopped) return;
      n = stream.read_some(boost::asio::buffer(buffer), ec);
    }
    const std::int64_t now = monotonic_ns();
    if (ec == boost::asio::error::would_block || ec == boost::asio::error::try_again) {
      read_until_end(stream, buffer, stopped, hold, std::move(received), std::move(ended), std::move(before_read));
      return;
    }
    if (!ec && n > 0) {
      received(std::span<const std::uint8_t>(buffer.data(), n), now);
      auto read_on = [&stream, &buffer, &stopped, &hold, received, ended, before_read]() mutable {
        if (!stopped) read_until_end(stream, buffer, stopped, hold, std::move(received), std::move(ended), std::move(before_read));
      };
      if (!hold.wait_then(read_on)) read_on();
      return;
    }
    ended(now);
  });
}

}  // namespace hilbench
