#pragma once
// The control channel: newline-delimited JSON over TCP, one request per line, one response per line,
// many clients at once, on the serve session's io_context. Transport and validation of the envelope
// (JSON syntax, line length, token) live here; what a request does is the handler's business.
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <nlohmann/json.hpp>

namespace hilbench {

class ControlServer {
 public:
  using Handler = std::function<nlohmann::json(const nlohmann::json& request)>;
  static constexpr std::size_t kMaxLine = 64 * 1024;

  // Binding anything but loopback without a token is refused (ConfigError).
  ControlServer(boost::asio::io_context& io, const std::string& host_port, std::string token, Handler handler);
  ~ControlServer();
  void stop();

  [[nodiscard]] std::string endpoint() const;  // "127.0.0.1:PORT" as bound
  [[nodiscard]] std::uint64_t requests() const { return requests_; }
  [[nodiscard]] std::uint64_t refused() const { return refused_; }
  [[nodiscard]] std::uint64_t errors() const { return errors_; }

  // One request line in, one response out (used by the connections; public for tests).
  [[nodiscard]] nlohmann::json respond(const std::string& line);

 private:
  class Connection;
  void accept_next();

  boost::asio::ip::tcp::acceptor acceptor_;
  std::string token_;
  Handler handler_;
  std::set<std::shared_ptr<Connection>> connections_;
  std::uint64_t requests_ = 0, refused_ = 0, errors_ = 0;
  bool stopped_ = false;
};

}  // namespace hilbench
