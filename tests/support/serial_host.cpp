#include "serial_host.hpp"

#include <termios.h>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "core/termios_speed.hpp"

namespace hilbench::test {

SerialHost::SerialHost(const std::string& path, long baud) {
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  if (!configure_raw(fd_, baud)) throw std::runtime_error("cannot configure " + path);
}

SerialHost::~SerialHost() { close(); }

void SerialHost::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SerialHost::discard_input() {
  if (fd_ >= 0) tcflush(fd_, TCIFLUSH);
}

void SerialHost::write(const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else {
      pollfd p{fd_, POLLOUT, 0};
      poll(&p, 1, 100);
    }
  }
}

void SerialHost::write_float(float value) {
  std::vector<std::uint8_t> b(4);
  std::memcpy(b.data(), &value, 4);
  write(b);
}

std::vector<std::uint8_t> SerialHost::read(std::size_t n, double timeout_s) {
  std::vector<std::uint8_t> out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (out.size() < n) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    std::uint8_t buffer[4096];
    const ssize_t got = ::read(fd_, buffer, std::min(sizeof buffer, n - out.size()));
    if (got > 0) out.insert(out.end(), buffer, buffer + got);
  }
  return out;
}

std::string SerialHost::read_line(double timeout_s) {
  std::string line;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (line.empty() || line.back() != '\n') {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    const auto b = read(1, left);
    if (b.empty()) break;
    line += static_cast<char>(b[0]);
  }
  return line;
}

AeroPacket AeroPacket::decode(const std::vector<std::uint8_t>& b) {
  if (b.size() != 24) throw std::runtime_error("short packet: " + std::to_string(b.size()) + " bytes");
  AeroPacket p;
  std::memcpy(&p.time, &b[0], 4);
  std::memcpy(&p.output, &b[4], 4);
  std::memcpy(&p.control, &b[8], 4);
  std::memcpy(&p.control_bits, &b[8], 4);
  std::memcpy(&p.potentiometer, &b[12], 4);
  std::memcpy(&p.control_time, &b[16], 4);
  std::memcpy(&p.dt, &b[20], 4);
  return p;
}

AeroPacket open_and_boot(SerialHost& host, double timeout_s) {
  const std::string banner = host.read_line(timeout_s);
  if (banner != "--- MCU starting ---\r\n") throw std::runtime_error("unexpected banner: '" + banner + "'");
  return AeroPacket::decode(host.read(24, timeout_s));
}

}  // namespace hilbench::test
