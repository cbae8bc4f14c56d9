#include "websocket_session.hpp"

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/json_wire.hpp"

namespace hilbench {

namespace beast = boost::beast;
namespace websocket = boost::beast::websocket;

namespace {
// Replies to a page that never reads would pile up; past this many the page is disconnected.
constexpr std::size_t kMaxQueuedReplies = 256;
// How much of a message one read takes at most.
constexpr std::size_t kReadPiece = 16 * 1024;
}  // namespace

WebSocketSession::WebSocketSession(std::shared_ptr<DashboardServer::Core> core, boost::asio::ip::tcp::socket socket)
    : core_(std::move(core)), ws_(std::move(socket)) {}

void WebSocketSession::start(beast::http::request<beast::http::string_body> request) {
  // Beast's server defaults close a peer that sends nothing for 5 minutes; a page that only watches
  // sends nothing, so keep it alive with pings (browsers answer them by themselves).
  auto timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
  timeouts.keep_alive_pings = true;
  ws_.set_option(timeouts);
  // The message limit is enforced in read_next(), not by beast: beast closes an oversized message's
  // connection while the rest of it is still arriving, and its teardown stops reading at the first
  // synchronous read (boostorg/beast#1373), so the socket is closed with unread data, the kernel sends a
  // reset and the peer may never read the close frame (1009) telling it why.
  ws_.read_message_max(0);  // no limit of its own
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().set_option(boost::asio::socket_base::send_buffer_size(DashboardServer::kPageSendBufferBytes), ignored);
  ws_.text(true);
  auto self = shared_from_this();
  ws_.async_accept(request, [this, self](const beast::error_code& ec) {
    if (ec || core_->stopped) return fail();
    nlohmann::json info = core_->info();
    info["type"] = "info";
    send(info);
    // Without a token the page streams at once; with one it must say hello with the token first.
    authenticated_ = !core_->token_required();
    if (authenticated_) {
      core_->stream_from(self);
    } else {
      core_->pending.insert(self);
    }
    read_next();
  });
}

void WebSocketSession::read_next() {
  auto self = shared_from_this();
  // A message is read piece by piece; past the limit the rest is read and dropped (memory stays bounded),
  // and when it ends the connection is closed with 1009 by the closing handshake, which lets the peer
  // read the reason before the socket goes.
  ws_.async_read_some(buffer_, kReadPiece, [this, self](const beast::error_code& ec, std::size_t) {
    if (ec || core_->stopped) return fail();
    if (buffer_.size() > DashboardServer::kMaxMessage) {
      oversized_ = true;
      buffer_.consume(buffer_.size());
    }
    if (!ws_.is_message_done()) return read_next();
    if (oversized_) return close_too_big();
    const bool text = ws_.got_text();
    std::string message = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (!text) {
      ++core_->bad_messages;
      send({{"type", "error"}, {"error", "binary messages are not understood; send JSON text, e.g. {\"cmd\":\"state\"}"}});
    } else {
      on_message(message);
    }
    if (!closed_) read_next();
  });
}

void WebSocketSession::on_message(const std::string& text) {
  nlohmann::json request;
  try {
    request = parse_json_text(text);
  } catch (const ConfigError& e) {
    ++core_->bad_messages;
    send({{"type", "error"}, {"error", e.what()}});
    return;
  }
  if (!request.is_object()) {
    ++core_->bad_messages;
    send({{"type", "error"}, {"error", "expected a JSON object, got " + request.dump()}});
    return;
  }
  // The page numbers its requests to match the replies; the rest is the control channel's request.
  nlohmann::json reply = {{"type", "reply"}};
  if (const auto id = request.find("id"); id != request.end()) {
    reply["id"] = *id;
    request.erase("id");
  }
  // Compared as JSON: value("cmd", "") would throw on a "cmd" that is not a string (the dispatcher names
  // that error), and the exception would end the server.
  if (const auto cmd = request.find("cmd"); cmd != request.end() && *cmd == "hello") {
    const auto token = request.find("token");
    const bool ok = !core_->token_required() ||
                    (token != request.end() && token->is_string() && core_->token_opens(token->get<std::string>()));
    reply["ok"] = ok;
    if (!ok) {
      reply["error"] = token == request.end() ? "refused: missing token" : "refused: wrong token";
    } else if (!authenticated_) {
      authenticated_ = true;
      auto self = shared_from_this();
      core_->pending.erase(self);
      core_->stream_from(self);
    }
    send(reply);
    return;
  }
  if (!authenticated_) {
    reply["ok"] = false;
    reply["error"] = "refused: this dashboard needs the control token; send {\"cmd\":\"hello\",\"token\":...} first";
    send(reply);
    return;
  }
  reply.update(core_->hooks.act(std::move(request)));
  send(reply);
}

void WebSocketSession::send(const nlohmann::json& message) {
  enqueue(std::make_shared<const std::string>(wire_json(message)), false);
}

bool WebSocketSession::send_frame(const std::shared_ptr<const std::string>& frame) {
  if (closed_) return false;
  if (frames_queued_ >= DashboardServer::kMaxQueuedFrames) {
    // Its socket has taken nothing for kStalledPageS: a page that stopped reading (a frozen tab, a peer
    // gone without a word). It is let go rather than held on to; a live page reconnects by itself.
    if (++frames_refused_in_row_ >= core_->stalled_after_frames()) {
      ++core_->pages_dropped_stalled;
      fail();
    }
    return false;
  }
  frames_refused_in_row_ = 0;
  enqueue(frame, true);
  return true;
}

void WebSocketSession::enqueue(std::shared_ptr<const std::string> text, bool is_frame) {
  if (closed_) return;
  if (!is_frame && outbox_.size() - frames_queued_ >= kMaxQueuedReplies) return fail();
  outbox_.push_back({std::move(text), is_frame});
  if (is_frame) ++frames_queued_;
  if (!writing_) write_next();
}

void WebSocketSession::write_next() {
  if (outbox_.empty() || closed_) {
    writing_ = false;
    return;
  }
  writing_ = true;
  auto self = shared_from_this();
  ws_.async_write(boost::asio::buffer(*outbox_.front().text), [this, self](const beast::error_code& ec, std::size_t) {
    if (ec) return fail();
    if (outbox_.front().is_frame) --frames_queued_;
    outbox_.pop_front();
    write_next();
  });
}

void WebSocketSession::fail() {
  if (closed_) return;
  closed_ = true;
  core_->forget(this);
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

void WebSocketSession::close() { fail(); }

void WebSocketSession::close_too_big() {
  if (closed_) return;
  closed_ = true;  // no new writes; one in flight finishes first (beast orders the close after it)
  core_->forget(this);
  auto self = shared_from_this();
  ws_.async_close(websocket::close_reason(websocket::close_code::too_big, "message over the dashboard's limit"),
                  [this, self](const beast::error_code&) {
                    beast::error_code ignored;
                    beast::get_lowest_layer(ws_).socket().close(ignored);
                  });
}

}  // namespace hilbench
