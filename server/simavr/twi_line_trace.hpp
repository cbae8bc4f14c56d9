#pragma once
// The TWI bus in a VCD: SDA and SCL as a logic analyser shows them, drawn from the TWI master's timed
// steps (simavr has no pin-level TWI), and the bus decoded: each byte with its ACK, the AS5600
// register pointer a write sets, and the 16-bit value a read returns (high byte first). A START is SDA
// falling a quarter period in, while SCL is high; a STOP is SDA rising at the end of its period, the
// instant the master's STOP completes, so START-to-STOP on the lines is the read time the board reports.
#include <cstdint>
#include <vector>

#include "avr_twi_master.hpp"
#include "trace/vcd_writer.hpp"

namespace hilbench {

class TwiLineTrace final : public TwiBusObserver {
 public:
  TwiLineTrace(VcdWriter& vcd, const std::string& scope);
  void start(std::int64_t t_ns, std::int64_t period_ns) override;
  void byte(std::int64_t t_ns, std::int64_t period_ns, std::uint8_t value, bool ack) override;
  void stop(std::int64_t t_ns, std::int64_t period_ns) override;

 private:
  VcdWriter& vcd_;
  VcdWriter::Id sda_, scl_, data_, ack_, address_, reg_, value_;
  bool expect_address_ = false;
  bool reading_ = false;
  std::vector<std::uint8_t> received_;
};

}  // namespace hilbench
