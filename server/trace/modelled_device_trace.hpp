#pragma once
// The protocol-level device's side of a --vcd file (`hilbench serve`, `hilbench firmware --in-process`):
// its UART's RX and TX lines and bytes under "<scope>.uart", the modelled I²C read window under
// "<scope>.i2c" (high from the read's START to its STOP: there are no SDA/SCL pins at this level), and
// the plant under "plant". An McuEngine trace (mcu/mcu_trace.hpp).
#include <memory>
#include <optional>
#include <string>

#include "mcu/mcu_trace.hpp"
#include "plant_trace.hpp"
#include "trace_signals.hpp"
#include "uart_line_trace.hpp"
#include "vcd_writer.hpp"

namespace hilbench {

class ModelledDeviceTrace final : public McuTrace {
 public:
  ModelledDeviceTrace(VcdWriter& vcd, const std::string& scope, const TraceSignals& signals, const PlantSimulator& plant);

  void plant_at(BenchNs t, const PlantSimulator& plant) override;
  void received(BenchNs landed, std::uint8_t value, BenchNs byte_time) override;
  void sent(BenchNs release, std::uint8_t value, BenchNs byte_time) override;
  void i2c_read(BenchNs begin, BenchNs end) override;

  [[nodiscard]] std::uint64_t i2c_reads() const { return i2c_reads_; }

 private:
  VcdWriter& vcd_;
  std::optional<UartLineTrace> rx_, tx_;
  std::optional<VcdWriter::Id> i2c_;
  std::optional<PlantTrace> plant_;
  std::uint64_t i2c_reads_ = 0;
};

}  // namespace hilbench
