#pragma once
#include <string>

#include <boost/asio/ip/tcp.hpp>

namespace hilbench {

struct HostPort {
  std::string host;
  unsigned short port = 0;
};

// "HOST:PORT" or ":PORT" (loopback); ConfigError naming `option` otherwise.
[[nodiscard]] HostPort parse_host_port(const std::string& text, const std::string& option);
[[nodiscard]] bool is_loopback(const std::string& host);

// Opens, binds and listens `acceptor` on HOST:PORT (port 0 picks a free one); ConfigError naming
// `option` (e.g. "--tcp") on a bad address or a failed bind.
void listen_on(boost::asio::ip::tcp::acceptor& acceptor, const HostPort& where, const std::string& option, int backlog);

}  // namespace hilbench
