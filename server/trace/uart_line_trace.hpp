#pragma once
// One UART direction in a VCD: the line as a logic analyser sees it (idle high, a start bit, eight data
// bits LSB first, the stop bit) and the byte it carries as an 8-bit value from its start bit on. The
// benches know bytes, not bit levels (simavr's UART and the protocol-level engine both deliver whole
// bytes), so the line is drawn from each byte's start time and the bit time; a byte reported while the
// previous frame is still on the wire starts after it, as a shift register would send it.
#include <cstdint>
#include <string>

#include "vcd_writer.hpp"

namespace hilbench {

class UartLineTrace {
 public:
  UartLineTrace(VcdWriter& vcd, const std::string& scope, const std::string& line_name, const std::string& byte_name)
      : vcd_(vcd), line_(vcd.add_wire(scope, line_name, 1, 1)), byte_(vcd.add_wire(scope, byte_name, 8, 0)) {}

  // A frame of 1 start + 8 data + `stop_bits` stop bits starting at t_ns (or when the line is free).
  void frame(std::int64_t t_ns, std::uint8_t value, double bit_ns, int stop_bits = 1) {
    const std::int64_t start = t_ns < busy_until_ ? busy_until_ : t_ns;
    const auto at = [&](int bit) { return start + static_cast<std::int64_t>(bit * bit_ns + 0.5); };
    vcd_.set(line_, start, 0);
    vcd_.set(byte_, start, value);
    for (int k = 0; k < 8; ++k) vcd_.set(line_, at(1 + k), (value >> k) & 1u);
    vcd_.set(line_, at(9), 1);
    busy_until_ = at(9 + stop_bits);
    ++frames_;
  }
  [[nodiscard]] std::uint64_t frames() const { return frames_; }

 private:
  VcdWriter& vcd_;
  VcdWriter::Id line_, byte_;
  std::int64_t busy_until_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace hilbench
