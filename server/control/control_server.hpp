#pragma once
// The control channel: newline-delimited JSON over TCP, one request per line, one response per line,
// many clients at once, on the serve session's io_context. Transport and validation of the envelope
// (JSON syntax, token) is the dispatcher's, shared with the web dashboard; the line framing lives here.
#include <cstdint>
#include <memory>
#include <set>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <nlohmann/json.hpp>

#include "control_dispatch.hpp"

namespace hilbench {

class ControlServer {
 public:
  static constexpr std::size_t kMaxLine = 64 * 1024;
  // Replies a client has not read yet, per connection, beyond which its further requests wait in TCP.
  static constexpr std::size_t kMaxQueuedReplyBytes = 1024 * 1024;

  // Binding anything but loopback without a token is refused (ConfigError). `dispatcher` outlives this.
  ControlServer(boost::asio::io_context& io, const std::string& host_port, ControlDispatcher& dispatcher);
  ~ControlServer();
  void stop();

  [[nodiscard]] std::string endpoint() const;  // "127.0.0.1:PORT" as bound
  [[nodiscard]] std::uint64_t requests() const { return dispatcher_.requests(); }
  [[nodiscard]] std::uint64_t refused() const { return dispatcher_.refused(); }
  [[nodiscard]] std::uint64_t errors() const { return dispatcher_.errors(); }

  // One request line in, one response out (used by the connections; public for tests).
  [[nodiscard]] nlohmann::json respond(const std::string& line) { return dispatcher_.respond(line); }

 private:
  class Connection;
  void accept_next();

  boost::asio::ip::tcp::acceptor acceptor_;
  ControlDispatcher& dispatcher_;
  std::set<std::shared_ptr<Connection>> connections_;
  bool stopped_ = false;
};

}  // namespace hilbench
