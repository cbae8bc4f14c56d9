#include "web_client.hpp"

#include <cctype>
#include <stdexcept>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>

namespace hilbench::test {

namespace beast = boost::beast;
namespace http = boost::beast::http;
using boost::asio::ip::tcp;

int http_port(const std::string& ready_line) {
  // " http HOST:PORT" (no std::regex: GCC 12 under ASan warns maybe-uninitialized inside libstdc++'s).
  const auto at = ready_line.find(" http ");
  const auto colon = at == std::string::npos ? at : ready_line.find(':', at + 6);
  const auto space = colon == std::string::npos ? colon : ready_line.find(' ', at + 6);
  if (colon == std::string::npos || (space != std::string::npos && space < colon) ||
      colon + 1 >= ready_line.size() || !std::isdigit(static_cast<unsigned char>(ready_line[colon + 1]))) {
    throw std::runtime_error("no http endpoint in: " + ready_line);
  }
  return std::stoi(ready_line.substr(colon + 1));
}

HttpReply http_request(int port, const std::string& method, const std::string& target) {
  boost::asio::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(std::chrono::seconds(10));
  stream.connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  http::request<http::string_body> req{http::string_to_verb(method), target, 11};
  req.set(http::field::host, "127.0.0.1");
  req.keep_alive(false);
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return {static_cast<int>(res.result_int()), std::string(res[http::field::content_type]), res.body()};
}

WebSocketClient::WebSocketClient(int port, const std::string& target) : ws_(io_) {
  beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
  beast::get_lowest_layer(ws_).connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  ws_.handshake("127.0.0.1:" + std::to_string(port), target);
  beast::get_lowest_layer(ws_).expires_never();
}

WebSocketClient::~WebSocketClient() {
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

void WebSocketClient::send_text(const std::string& text) {
  ws_.text(true);
  // The server may close the connection while a long message is still being written (a message over its
  // limit is answered with close 1009 as soon as the header says how long it is): that is not the
  // client's error to raise here; what the server sent is read by next().
  beast::error_code ec;
  ws_.write(boost::asio::buffer(text), ec);
  last_write_error_ = ec;
}

void WebSocketClient::send_binary(const std::string& bytes) {
  ws_.binary(true);
  ws_.write(boost::asio::buffer(bytes));
  ws_.text(true);
}

std::optional<nlohmann::json> WebSocketClient::next(double timeout_s) {
  if (closed_) return std::nullopt;
  beast::flat_buffer buffer;
  std::optional<beast::error_code> result;
  ws_.async_read(buffer, [&](const beast::error_code& ec, std::size_t) { result = ec; });
  io_.restart();
  io_.run_for(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(timeout_s)));
  if (!result) {
    // Timed out: the read is still pending; close so nothing is left half done.
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().cancel(ignored);
    io_.restart();
    io_.run_for(std::chrono::seconds(1));
    closed_ = true;
    return std::nullopt;
  }
  if (*result) {
    closed_ = true;
    close_code_ = ws_.reason().code;
    return std::nullopt;
  }
  return nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
}

std::optional<nlohmann::json> WebSocketClient::next_of(const std::string& type, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    const double left = std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
    auto m = next(std::max(0.01, left));
    if (!m) return std::nullopt;
    if (m->value("type", "") == type) return m;
  }
  return std::nullopt;
}

nlohmann::json WebSocketClient::request(nlohmann::json body, double timeout_s) {
  const int id = next_id_++;
  body["id"] = id;
  send_text(body.dump());
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    auto m = next_of("reply", std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count());
    if (!m) break;
    if (m->value("id", 0) == id) return *m;
  }
  throw std::runtime_error("no reply to " + body.dump());
}

}  // namespace hilbench::test
