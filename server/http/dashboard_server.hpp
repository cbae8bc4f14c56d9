#pragma once
// The live web dashboard (`--http HOST:PORT`): one page (embedded assets) and a WebSocket that streams
// the device's state to every connected page at a fixed rate and carries the page's actions back.
// Everything runs on the caller's io_context — the serve session's I/O thread, never the real-time
// release thread — and a slow or stalled page loses frames instead of making anything wait or grow.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

namespace hilbench {

// What the dashboard shows and does; the serve session and the replay each provide one.
struct DashboardHooks {
  std::function<nlohmann::json()> info;    // static description (plant, signals, controls), per client
  std::function<nlohmann::json()> sample;  // one state frame, called at the stream rate
  // One action from the page, with its token if the server needs one; the response has "ok" and, on
  // failure, "error" (the control channel's envelope).
  std::function<nlohmann::json(nlohmann::json request)> act;
};

struct DashboardOptions {
  std::string host_port;  // as given to --http
  std::string token;      // required for a non-loopback address; the page then asks for it
  std::string teacher_token;  // a lab's: opens every seat's page as well (either token will do)
  double rate_hz = 60.0;  // state frames per second while a page is connected
  std::string home = "/";  // the page served at "/": the device's ("/", index.html) or a lab's grid ("/lab.html")
};

class DashboardServer {
 public:
  static constexpr std::size_t kMaxMessage = 64 * 1024;  // request bodies and WebSocket messages
  static constexpr std::size_t kMaxQueuedFrames = 4;     // per page; beyond that frames are dropped
  // A page whose socket has taken no frame for this long (every frame refused, its queue full) is
  // disconnected and counted (pages_dropped_stalled): nothing is held for a page that stopped reading.
  static constexpr double kStalledPageS = 5.0;
  // The kernel's share of a page's queue (SO_SNDBUF, which Linux doubles): without it the send buffer
  // grows to megabytes for a page that reads nothing, which it takes a minute of frames to fill, and a
  // slow page is shown frames that old. Enough for a 200-seat lab's stream at 50 ms round trip.
  static constexpr int kPageSendBufferBytes = 128 * 1024;

  // ConfigError on a bad address, a failed bind, a non-loopback address without a token, or a rate
  // outside 1..1000 Hz.
  DashboardServer(boost::asio::io_context& io, DashboardOptions options, DashboardHooks hooks);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;
  void stop();

  [[nodiscard]] std::string endpoint() const;  // "127.0.0.1:PORT" as bound
  // Counters: frames sampled, sent, dropped (slow page), pages connected, pages dropped as stalled, HTTP
  // requests, bad messages.
  [[nodiscard]] nlohmann::json stats() const;

  struct Core;

 private:
  std::shared_ptr<Core> core_;
};

}  // namespace hilbench
