#pragma once
// One HTTP connection to the dashboard: serves the embedded page and /info, upgrades /ws to a
// WebSocket, answers anything else with a clear 404 / 405 / 400.
#include <memory>
#include <optional>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "dashboard_core.hpp"

namespace hilbench {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(std::shared_ptr<DashboardServer::Core> core, boost::asio::ip::tcp::socket socket);
  void start() { read_next(); }
  void close();

 private:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  using Response = boost::beast::http::response<boost::beast::http::string_body>;
  void read_next();
  void on_request(Request request);
  [[nodiscard]] Response route(const Request& request);
  void write(Response response);

  std::shared_ptr<DashboardServer::Core> core_;
  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::shared_ptr<Response> writing_;
};

}  // namespace hilbench
