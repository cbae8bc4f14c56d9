#pragma once
// State shared by the dashboard's acceptor, its HTTP and WebSocket sessions (internal to server/http).
// Sessions hold it by shared_ptr, so a handler that runs after the server is gone finds `stopped`
// instead of a dangling server.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <set>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include "dashboard_server.hpp"

namespace hilbench {

class WebSocketSession;
class HttpSession;

struct DashboardServer::Core : std::enable_shared_from_this<DashboardServer::Core> {
  Core(boost::asio::io_context& io, DashboardOptions o, DashboardHooks h)
      : io(io), acceptor(io), timer(io), options(std::move(o)), hooks(std::move(h)) {}

  void accept_next();
  void stream_from(std::shared_ptr<WebSocketSession> page);  // the page is authenticated: send it frames
  void forget(const WebSocketSession* page);
  void tick();
  [[nodiscard]] nlohmann::json info();
  // Frames in a row a page may refuse (its queue full) before it counts as stalled and is dropped.
  [[nodiscard]] std::uint64_t stalled_after_frames() const {
    return static_cast<std::uint64_t>(std::max(1.0, std::ceil(options.rate_hz * DashboardServer::kStalledPageS)));
  }
  [[nodiscard]] bool token_required() const { return !options.token.empty() || !options.teacher_token.empty(); }
  [[nodiscard]] bool token_opens(const std::string& t) const {
    return (!options.token.empty() && t == options.token) || (!options.teacher_token.empty() && t == options.teacher_token);
  }

  boost::asio::io_context& io;
  boost::asio::ip::tcp::acceptor acceptor;
  boost::asio::steady_timer timer;
  DashboardOptions options;
  DashboardHooks hooks;
  std::set<std::shared_ptr<WebSocketSession>> pages;      // authenticated pages receiving frames
  std::set<std::shared_ptr<WebSocketSession>> pending;    // connected, waiting for the token
  std::set<std::weak_ptr<HttpSession>, std::owner_less<std::weak_ptr<HttpSession>>> http_sessions;
  bool stopped = false;
  bool ticking = false;
  std::chrono::steady_clock::time_point next_tick{};
  std::uint64_t frames_sampled = 0, frames_sent = 0, frames_dropped = 0, http_requests = 0, bad_messages = 0;
  std::uint64_t pages_total = 0;
  std::uint64_t pages_dropped_stalled = 0;  // pages let go for taking no frame for kStalledPageS
  double sample_us_total = 0, sample_us_max = 0;
};

}  // namespace hilbench
