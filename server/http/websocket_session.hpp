#pragma once
// One dashboard page's WebSocket: state frames out (dropped, never queued without bound, when the page
// falls behind; the page itself dropped when it takes none for DashboardServer::kStalledPageS), actions in. Messages are JSON text; a bad one gets an error message back and the
// connection keeps serving.
#include <deque>
#include <memory>
#include <string>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "dashboard_core.hpp"

namespace hilbench {

class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(std::shared_ptr<DashboardServer::Core> core, boost::asio::ip::tcp::socket socket);
  // Completes the upgrade of `request`, sends the info message, then serves.
  void start(boost::beast::http::request<boost::beast::http::string_body> request);
  // A state frame shared by every page; false when this page is behind and the frame was dropped.
  bool send_frame(const std::shared_ptr<const std::string>& frame);
  void close();

 private:
  void send(const nlohmann::json& message);
  void enqueue(std::shared_ptr<const std::string> text, bool is_frame);
  void read_next();
  void on_message(const std::string& text);
  void write_next();
  void fail();
  // The message in progress went over DashboardServer::kMaxMessage: the closing handshake with 1009.
  void close_too_big();

  std::shared_ptr<DashboardServer::Core> core_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  bool oversized_ = false;  // the message being read went over the limit (its rest is dropped)
  struct Outgoing {
    std::shared_ptr<const std::string> text;
    bool is_frame;
  };
  std::deque<Outgoing> outbox_;
  std::size_t frames_queued_ = 0;
  std::uint64_t frames_refused_in_row_ = 0;  // frames refused since this page last took one
  bool writing_ = false;
  bool authenticated_ = false;
  bool closed_ = false;
};

}  // namespace hilbench
