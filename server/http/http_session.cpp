#include "http_session.hpp"

#include <chrono>

#include <boost/beast/websocket.hpp>

#include "core/json_wire.hpp"
#include "web_assets.hpp"
#include "websocket_session.hpp"

namespace hilbench {

namespace beast = boost::beast;
namespace http = boost::beast::http;

namespace {
constexpr auto kIdleTimeout = std::chrono::seconds(30);

http::response<http::string_body> text_response(http::status status, unsigned version, std::string body,
                                                std::string_view type = "text/plain; charset=utf-8") {
  http::response<http::string_body> r{status, version};
  r.set(http::field::content_type, std::string(type));
  r.body() = std::move(body);
  r.prepare_payload();
  return r;
}
}  // namespace

HttpSession::HttpSession(std::shared_ptr<DashboardServer::Core> core, boost::asio::ip::tcp::socket socket)
    : core_(std::move(core)), stream_(std::move(socket)) {}

void HttpSession::close() {
  beast::error_code ignored;
  stream_.socket().close(ignored);
}

void HttpSession::read_next() {
  parser_.emplace();
  parser_->body_limit(DashboardServer::kMaxMessage);
  stream_.expires_after(kIdleTimeout);
  auto self = shared_from_this();
  http::async_read(stream_, buffer_, *parser_, [this, self](const beast::error_code& ec, std::size_t) {
    if (core_->stopped) return;
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == boost::asio::error::operation_aborted) {
      return close();
    }
    if (ec) {
      // A request we cannot parse: say why, then close (the stream position is unknown).
      auto bad = text_response(http::status::bad_request, 11, "bad HTTP request: " + ec.message() + "\n");
      bad.keep_alive(false);
      return write(std::move(bad));
    }
    on_request(parser_->release());
  });
}

void HttpSession::on_request(Request request) {
  ++core_->http_requests;
  const std::string_view target(request.target().data(), request.target().size());
  const std::string_view path = target.substr(0, target.find('?'));
  if (beast::websocket::is_upgrade(request)) {
    if (path != "/ws") {
      auto r = text_response(http::status::not_found, request.version(), "no WebSocket at " + std::string(path) + " (the state stream is /ws)\n");
      r.keep_alive(false);
      return write(std::move(r));
    }
    // The socket now belongs to the WebSocket session; this HTTP session ends here.
    auto page = std::make_shared<WebSocketSession>(core_, stream_.release_socket());
    page->start(std::move(request));
    return;
  }
  write(route(request));
}

HttpSession::Response HttpSession::route(const Request& request) {
  const unsigned version = request.version();
  const std::string_view target(request.target().data(), request.target().size());
  const std::string path(target.substr(0, target.find('?')));
  Response r;
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    r = text_response(http::status::method_not_allowed, version,
                      std::string(request.method_string()) + " " + path + ": the dashboard only answers GET\n");
    r.set(http::field::allow, "GET, HEAD");
  } else if (path == "/info") {
    // What the page needs before it connects (whether to ask for a token); nothing of the live state.
    nlohmann::json info = core_->info();
    r = text_response(http::status::ok, version, wire_json(info) + "\n", "application/json");
  } else if (const WebAsset* asset = find_web_asset(path == "/" ? std::string_view(core_->options.home)
                                                    : path == "/index.html" ? "/" : std::string_view(path))) {
    r = text_response(http::status::ok, version, std::string(asset->body), asset->content_type);
  } else {
    r = text_response(http::status::not_found, version, "not found: " + path + " (the dashboard is at /)\n");
  }
  // The page is embedded in the binary: never let a browser keep a copy from another build.
  r.set(http::field::cache_control, "no-store");
  r.set(http::field::server, "hilbench");
  r.keep_alive(request.keep_alive());
  if (request.method() == http::verb::head) r.body().clear();
  return r;
}

void HttpSession::write(Response response) {
  writing_ = std::make_shared<Response>(std::move(response));
  auto self = shared_from_this();
  http::async_write(stream_, *writing_, [this, self](const beast::error_code& ec, std::size_t) {
    if (ec || core_->stopped) return close();
    const bool keep = writing_->keep_alive();
    writing_.reset();
    if (!keep) return close();
    read_next();
  });
}

}  // namespace hilbench
