#pragma once
// A blocking TCP client on loopback for tests: connect, send, receive with a timeout, close (RAII).
#include <cstdint>
#include <span>
#include <string>

namespace hilbench::test {

class TcpClient {
 public:
  // Connects to 127.0.0.1:port; connected() says whether it worked.
  explicit TcpClient(int port);
  ~TcpClient();
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;

  [[nodiscard]] bool connected() const { return fd_ >= 0; }
  [[nodiscard]] int fd() const { return fd_; }
  void send(std::span<const std::uint8_t> bytes);
  void send(const std::string& bytes);
  // Up to n bytes, waiting at most timeout_s for each read; fewer when the peer closes or the time is up.
  [[nodiscard]] std::string receive(std::size_t n, double timeout_s = 5.0);
  // True when the peer has closed (a read returns end of stream within timeout_s).
  [[nodiscard]] bool closed_by_peer(double timeout_s = 5.0);
  void close();

 private:
  int fd_ = -1;
};

// The port of a ready line's "scheme://127.0.0.1:PORT" word.
[[nodiscard]] int port_of(const std::string& url);

}  // namespace hilbench::test
