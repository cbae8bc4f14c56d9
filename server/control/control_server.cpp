#include "control_server.hpp"

#include <array>
#include <deque>

#include <boost/asio/write.hpp>

#include "core/config_error.hpp"
#include "core/json_wire.hpp"
#include "transport/host_port.hpp"

namespace hilbench {

using boost::asio::ip::tcp;

class ControlServer::Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(ControlServer& server, tcp::socket socket) : server_(server), socket_(std::move(socket)) {}

  void start() { read_more(); }
  void close() {
    boost::system::error_code ignored;
    socket_.close(ignored);
  }

 private:
  void read_more() {
    auto self = shared_from_this();
    socket_.async_read_some(boost::asio::buffer(buffer_), [this, self](const boost::system::error_code& ec, std::size_t n) {
      if (ec) {
        server_.connections_.erase(self);
        return;
      }
      parsed_ = 0;
      filled_ = n;
      take_lines();
    });
  }

  // Answers the lines of the chunk read, then reads on; stops part way while the replies waiting for
  // the client pass kMaxQueuedReplyBytes (a client that sends and never reads), and goes on from there
  // once it has taken them: TCP then holds the client back instead of the server buffering for it.
  void take_lines() {
    while (parsed_ < filled_) {
      if (queued_bytes_ > kMaxQueuedReplyBytes) {
        held_ = true;  // write_next() resumes
        return;
      }
      const char c = buffer_[parsed_++];
      if (c == '\n') {
        if (overlong_) {
          overlong_ = false;  // the rest of the overlong line ends here; its error was already sent
        } else {
          reply(server_.respond(line_));
        }
        line_.clear();
      } else if (!overlong_) {
        line_ += c;
        if (line_.size() > kMaxLine) {
          // Answer at once and drop the rest of the line, so a client cannot make us buffer without bound.
          server_.dispatcher_.count_error();
          reply({{"ok", false}, {"error", "line over 65536 bytes (requests are one JSON object per line)"}});
          line_.clear();
          overlong_ = true;
        }
      }
    }
    read_more();
  }

  void reply(const nlohmann::json& response) {
    const bool idle = outbox_.empty();
    outbox_.push_back(wire_json(response) + "\n");
    queued_bytes_ += outbox_.back().size();
    if (idle) write_next();
  }

  void write_next() {
    auto self = shared_from_this();
    boost::asio::async_write(socket_, boost::asio::buffer(outbox_.front()), [this, self](const boost::system::error_code& ec, std::size_t) {
      if (ec) {
        // The client is gone; no read may be pending to notice it (held_), so forget it here.
        close();
        server_.connections_.erase(self);
        return;
      }
      queued_bytes_ -= outbox_.front().size();
      outbox_.pop_front();
      if (!outbox_.empty()) write_next();
      if (held_ && queued_bytes_ <= kMaxQueuedReplyBytes) {
        held_ = false;
        take_lines();
      }
    });
  }

  ControlServer& server_;
  tcp::socket socket_;
  std::array<char, 4096> buffer_{};
  std::size_t parsed_ = 0, filled_ = 0;  // buffer_[parsed_, filled_) is read but not yet answered
  std::string line_;
  bool overlong_ = false;
  std::deque<std::string> outbox_;
  std::size_t queued_bytes_ = 0;  // in outbox_
  bool held_ = false;             // take_lines() stopped for the outbox; no read is pending
};

ControlServer::ControlServer(boost::asio::io_context& io, const std::string& host_port, ControlDispatcher& dispatcher)
    : acceptor_(io), dispatcher_(dispatcher) {
  const HostPort hp = parse_host_port(host_port, "--control");
  if (!is_loopback(hp.host) && !dispatcher_.requires_token()) {
    throw ConfigError("--control " + host_port + ": binding to a non-loopback address needs --control-token TOKEN");
  }
  listen_on(acceptor_, hp, "--control", 16);
  accept_next();
}

ControlServer::~ControlServer() { stop(); }

void ControlServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  for (const auto& c : connections_) c->close();
  connections_.clear();
}

std::string ControlServer::endpoint() const {
  const auto ep = acceptor_.local_endpoint();
  return ep.address().to_string() + ":" + std::to_string(ep.port());
}

void ControlServer::accept_next() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (stopped_ || ec == boost::asio::error::operation_aborted) return;
    if (!ec) {
      auto connection = std::make_shared<Connection>(*this, std::move(socket));
      connections_.insert(connection);
      connection->start();
    }
    accept_next();
  });
}

}  // namespace hilbench
