#pragma once
// The web dashboard of a real lockstep ServeSession, served to one connection at a time over an in-memory
// stream: a socketpair whose server end is handed to the dashboard's own HttpSession, as its acceptor
// hands an accepted TCP socket (the sessions use only stream reads and writes, which a Unix socket does
// alike), so that a harness drives the real HTTP parser, router, upgrade and WebSocket session with no
// port, no TIME_WAIT and no other client. The hooks are the ones ServeSession gives its dashboard.
#include <sys/socket.h>

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <span>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>

#include "control/control_dispatch.hpp"
#include "http/dashboard_core.hpp"
#include "http/http_session.hpp"
#include "serve/serve_session.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::fuzz {

class DashboardRig {
 public:
  // `token`: the control token the page must say hello with ("" none).
  explicit DashboardRig(const std::string& token) {
    ServeOptions options;
    options.clock = ClockMode::lockstep;
    options.realtime = false;
    options.device.boot_ms = 0;
    options.control_token = token;
    auto transport = std::make_unique<MemoryTransport>();
    host_ = transport.get();
    session_ = std::make_unique<ServeSession>(io_, options, std::move(transport));
    (void)session_->start();
    host_->host_open(0);
    dispatcher_ = std::make_unique<ControlDispatcher>(token, [this](const nlohmann::json& request) { return session_->control(request); });
    // 1 frame per second: a page gets its first frame when it connects, and no input lasts long enough
    // for a second one, so the bytes a run writes do not depend on how fast it ran.
    core_ = std::make_shared<DashboardServer::Core>(
        io_, DashboardOptions{"127.0.0.1:0", token, "", 1.0},
        DashboardHooks{[this] { return session_->dashboard_info(); }, [this] { return session_->dashboard_frame(); },
                       [this](nlohmann::json request) { return dispatcher_->respond(std::move(request)); }});
  }
  ~DashboardRig() {
    core_->stopped = true;
    core_->timer.cancel();
    io_.restart();
    io_.poll();
    session_->stop();
  }
  DashboardRig(const DashboardRig&) = delete;
  DashboardRig& operator=(const DashboardRig&) = delete;

  // One connection: `first` is written, and when `then` is not empty the client waits for the end of the
  // server's first response head ("\r\n\r\n", a WebSocket client waits for its 101) before writing it;
  // then the client shuts its writing side and reads until the server closes. Returns what the server
  // wrote. A server that never closes the connection hangs here: libFuzzer reports the input as a timeout.
  std::string serve(std::span<const std::uint8_t> first, std::span<const std::uint8_t> then = {}) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) throw std::runtime_error("socketpair failed");
    boost::asio::ip::tcp::socket server(io_), client(io_);
    server.assign(boost::asio::ip::tcp::v4(), fds[0]);
    client.assign(boost::asio::ip::tcp::v4(), fds[1]);
    auto session = std::make_shared<HttpSession>(core_, std::move(server));
    core_->http_sessions.insert(session);
    session->start();
    session.reset();

    std::string received;
    bool closed = false, sent_then = then.empty();
    std::array<char, 16 * 1024> buffer{};
    const auto finish_writing = [&] {
      boost::system::error_code ignored;
      client.shutdown(boost::asio::socket_base::shutdown_send, ignored);
    };
    const auto write_then = [&] {
      sent_then = true;
      boost::asio::async_write(client, boost::asio::buffer(then.data(), then.size()), [&](const boost::system::error_code&, std::size_t) {
        finish_writing();
      });
    };
    std::function<void()> read_more = [&] {
      client.async_read_some(boost::asio::buffer(buffer), [&](const boost::system::error_code& ec, std::size_t n) {
        if (ec) {
          closed = true;
          return;
        }
        received.append(buffer.data(), n);
        if (!sent_then && received.find("\r\n\r\n") != std::string::npos) write_then();
        read_more();
      });
    };
    boost::asio::async_write(client, boost::asio::buffer(first.data(), first.size()), [&](const boost::system::error_code&, std::size_t) {
      if (then.empty()) finish_writing();
    });
    read_more();
    while (!closed) {
      if (io_.run_one() == 0) break;  // nothing left to run and the server did not close: cannot happen
    }
    // The frame timer may still wait for its next tick; nothing else is pending once the server has closed.
    core_->timer.cancel();
    io_.restart();
    io_.poll();
    io_.restart();
    if (!closed) throw std::logic_error("the dashboard neither closed the connection nor had anything left to do");
    return received;
  }

  [[nodiscard]] DashboardServer::Core& core() { return *core_; }

 private:
  boost::asio::io_context io_;
  MemoryTransport* host_ = nullptr;
  std::unique_ptr<ServeSession> session_;
  std::unique_ptr<ControlDispatcher> dispatcher_;
  std::shared_ptr<DashboardServer::Core> core_;
};

}  // namespace hilbench::fuzz
