#pragma once
// The host side of a serial link for tests: opens a tty (the pty slave), configures it raw at a baud
// rate, and reads with deadlines.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hilbench::test {

class SerialHost {
 public:
  SerialHost(const std::string& path, long baud);
  ~SerialHost();
  SerialHost(const SerialHost&) = delete;
  SerialHost& operator=(const SerialHost&) = delete;

  void write(const std::vector<std::uint8_t>& bytes);
  void write_float(float value);
  // Exactly n bytes, or fewer if the timeout passes first.
  std::vector<std::uint8_t> read(std::size_t n, double timeout_s = 5.0);
  std::string read_line(double timeout_s = 5.0);  // up to and including '\n'
  void close();
  // Drops what the port has received and not read, as pyserial's open does (reset_input_buffer).
  void discard_input();
  [[nodiscard]] int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

// The AeroShield telemetry struct, decoded as a host script would.
struct AeroPacket {
  std::uint32_t time = 0;
  float output = 0, control = 0, potentiometer = 0;
  std::uint32_t control_time = 0, dt = 0;
  std::uint32_t control_bits = 0;
  static AeroPacket decode(const std::vector<std::uint8_t>& bytes);
};

// Opens the port, waits for the banner and the boot packet.
AeroPacket open_and_boot(SerialHost& host, double timeout_s = 10.0);

}  // namespace hilbench::test
