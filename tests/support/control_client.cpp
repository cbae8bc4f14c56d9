#include "control_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>

namespace hilbench::test {

ControlClient::ControlClient(int port) {
  fd_ = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) throw std::runtime_error("cannot connect to control port");
  timeval tv{10, 0};
  setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
}

ControlClient::~ControlClient() {
  if (fd_ >= 0) close(fd_);
}

nlohmann::json ControlClient::request(const std::string& line) {
  const std::string out = line + "\n";
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = send(fd_, out.data() + done, out.size() - done, MSG_NOSIGNAL);
    if (n <= 0) throw std::runtime_error("control send failed");
    done += static_cast<std::size_t>(n);
  }
  while (pending_.find('\n') == std::string::npos) {
    char buffer[4096];
    const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) throw std::runtime_error("control connection closed or timed out");
    pending_.append(buffer, static_cast<std::size_t>(n));
  }
  const auto nl = pending_.find('\n');
  const std::string reply = pending_.substr(0, nl);
  pending_.erase(0, nl + 1);
  return nlohmann::json::parse(reply);
}

int control_port(const std::string& ready_line) {
  const auto at = ready_line.find(" control ");
  if (at == std::string::npos) throw std::runtime_error("no control endpoint in: " + ready_line);
  return std::stoi(ready_line.substr(ready_line.rfind(':') + 1));
}

}  // namespace hilbench::test
