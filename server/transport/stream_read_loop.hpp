#pragma once
// The read loop every transport runs on its Boost.Asio stream: one read always pending, each chunk
// handed on with the CLOCK_MONOTONIC time its read completed (the start of the modelled wire), and one
// call of `ended` on end of stream or an error. Cancellation (stop) ends it silently.
#include <cstdint>
#include <span>

#include <boost/asio/buffer.hpp>
#include <boost/asio/error.hpp>

#include "realtime/realtime_thread.hpp"

namespace hilbench {

template <class Stream, class Buffer, class Received, class Ended>
void read_until_end(Stream& stream, Buffer& buffer, const bool& stopped, Received received, Ended ended) {
  stream.async_read_some(boost::asio::buffer(buffer), [&stream, &buffer, &stopped, received, ended](
                                                          const boost::system::error_code& ec, std::size_t n) mutable {
    const std::int64_t now = monotonic_ns();
    if (stopped || ec == boost::asio::error::operation_aborted) return;
    if (!ec && n > 0) {
      received(std::span<const std::uint8_t>(buffer.data(), n), now);
      read_until_end(stream, buffer, stopped, std::move(received), std::move(ended));
      return;
    }
    ended(now);
  });
}

}  // namespace hilbench
