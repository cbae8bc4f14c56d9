#include "dashboard_server.hpp"

#include <algorithm>
#include <chrono>

#include "core/config_error.hpp"
#include "core/json_wire.hpp"
#include "http_session.hpp"
#include "transport/host_port.hpp"
#include "websocket_session.hpp"

namespace hilbench {

DashboardServer::DashboardServer(boost::asio::io_context& io, DashboardOptions options, DashboardHooks hooks) {
  if (!(options.rate_hz >= 1 && options.rate_hz <= 1000)) {
    throw ConfigError("--http-rate: expected 1..1000 frames per second, got " + std::to_string(options.rate_hz));
  }
  const HostPort where = parse_host_port(options.host_port, "--http");
  if (!is_loopback(where.host) && options.token.empty() && options.teacher_token.empty()) {
    throw ConfigError("--http " + options.host_port +
                      ": binding to a non-loopback address needs --control-token TOKEN (the page then asks for it)");
  }
  core_ = std::make_shared<Core>(io, std::move(options), std::move(hooks));
  listen_on(core_->acceptor, where, "--http", 16);
  core_->accept_next();
}

DashboardServer::~DashboardServer() { stop(); }

void DashboardServer::stop() {
  if (!core_ || core_->stopped) return;
  core_->stopped = true;
  boost::system::error_code ignored;
  core_->acceptor.close(ignored);
  core_->timer.cancel();
  // close() makes each page forget itself, so iterate over copies.
  const auto pages = core_->pages;
  const auto pending = core_->pending;
  for (const auto& p : pages) p->close();
  for (const auto& p : pending) p->close();
  for (const auto& weak : core_->http_sessions) {
    if (auto s = weak.lock()) s->close();
  }
  core_->http_sessions.clear();
}

std::string DashboardServer::endpoint() const {
  const auto ep = core_->acceptor.local_endpoint();
  return ep.address().to_string() + ":" + std::to_string(ep.port());
}

nlohmann::json DashboardServer::stats() const {
  return {{"frames_sampled", core_->frames_sampled}, {"frames_sent", core_->frames_sent},
          {"frames_dropped", core_->frames_dropped}, {"pages_connected", core_->pages.size()},
          {"pages_total", core_->pages_total},       {"pages_dropped_stalled", core_->pages_dropped_stalled},
          {"http_requests", core_->http_requests},
          {"bad_messages", core_->bad_messages},     {"rate_hz", core_->options.rate_hz},
          {"frame_cost_us_mean", core_->frames_sampled ? core_->sample_us_total / static_cast<double>(core_->frames_sampled) : 0.0},
          {"frame_cost_us_max", core_->sample_us_max}};
}

void DashboardServer::Core::accept_next() {
  auto self = shared_from_this();
  acceptor.async_accept([this, self](const boost::system::error_code& ec, boost::asio::ip::tcp::socket socket) {
    if (stopped || ec == boost::asio::error::operation_aborted) return;
    if (!ec) {
      // Forget sessions that have ended, so the list stays as long as the connections open now.
      std::erase_if(http_sessions, [](const auto& weak) { return weak.expired(); });
      auto session = std::make_shared<HttpSession>(self, std::move(socket));
      http_sessions.insert(session);
      session->start();
    }
    accept_next();
  });
}

nlohmann::json DashboardServer::Core::info() {
  nlohmann::json j = hooks.info();
  j["token_required"] = token_required();
  j["rate_hz"] = options.rate_hz;
  return j;
}

void DashboardServer::Core::stream_from(std::shared_ptr<WebSocketSession> page) {
  pages.insert(std::move(page));
  ++pages_total;
  if (ticking) return;
  // The stream runs only while a page watches: no page, no sampling, no cost.
  ticking = true;
  next_tick = std::chrono::steady_clock::now();
  tick();
}

void DashboardServer::Core::forget(const WebSocketSession* page) {
  std::erase_if(pages, [&](const auto& p) { return p.get() == page; });
  std::erase_if(pending, [&](const auto& p) { return p.get() == page; });
}

void DashboardServer::Core::tick() {
  if (stopped || pages.empty()) {
    ticking = false;
    return;
  }
  const auto started = std::chrono::steady_clock::now();
  nlohmann::json frame = hooks.sample();
  frame["type"] = "frame";
  frame["seq"] = frames_sampled++;
  const auto text = std::make_shared<const std::string>(wire_json(frame));
  // What a frame costs the I/O thread (sampling under the engine's lock, then JSON): the bench quotes it.
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  sample_us_total += us;
  sample_us_max = std::max(sample_us_max, us);
  const auto receivers = pages;  // a failing page removes itself
  for (const auto& page : receivers) {
    if (page->send_frame(text)) {
      ++frames_sent;
    } else {
      ++frames_dropped;
    }
  }
  // A fixed rate on absolute deadlines; after a stall (a suspended VM) start afresh rather than burst.
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / options.rate_hz));
  next_tick += period;
  const auto now = std::chrono::steady_clock::now();
  if (next_tick < now - period) next_tick = now;
  timer.expires_at(next_tick);
  auto self = shared_from_this();
  timer.async_wait([this, self](const boost::system::error_code& ec) {
    if (ec) {
      ticking = false;
      return;
    }
    tick();
  });
}

}  // namespace hilbench
