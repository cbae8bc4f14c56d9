#pragma once
// A small synchronous HTTP and WebSocket client (Boost.Beast) for tests of the dashboard server: it
// talks to a real `hilbench serve --http` / `hilbench replay` process over loopback TCP.
#include <chrono>
#include <optional>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

namespace hilbench::test {

// The dashboard port from a ready line ("... http 127.0.0.1:PORT ...").
int http_port(const std::string& ready_line);

struct HttpReply {
  int status = 0;
  std::string content_type;
  std::string body;
};
HttpReply http_request(int port, const std::string& method, const std::string& target);

class WebSocketClient {
 public:
  explicit WebSocketClient(int port, const std::string& target = "/ws");
  ~WebSocketClient();
  // Writes one text message; a connection the server closed meanwhile is not an exception (write_error()).
  void send_text(const std::string& text);
  void send_binary(const std::string& bytes);
  // The next message, or nullopt after timeout_s (or when the server closed the connection).
  std::optional<nlohmann::json> next(double timeout_s = 5.0);
  // The next message of this "type" (others are skipped), or nullopt.
  std::optional<nlohmann::json> next_of(const std::string& type, double timeout_s = 5.0);
  // Sends a request with a fresh id and returns the reply with that id.
  nlohmann::json request(nlohmann::json body, double timeout_s = 5.0);
  [[nodiscard]] bool closed() const { return closed_; }
  [[nodiscard]] unsigned close_code() const { return close_code_; }
  [[nodiscard]] const boost::system::error_code& write_error() const { return last_write_error_; }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  int next_id_ = 1;
  bool closed_ = false;
  unsigned close_code_ = 0;
  boost::system::error_code last_write_error_;
};

}  // namespace hilbench::test
