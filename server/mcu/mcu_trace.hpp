#pragma once
// What the protocol-level MCU engine shows a trace (--vcd of `serve`, and of `firmware --in-process`'s
// device): the plant wherever the firmware reads or drives it, each byte landing in its receiver and
// each byte it schedules for the wire, and the modelled I²C read window of a sensor read. Times are the
// engine's bench time. Optional: an engine without a trace pays one null check per event.
#include <cstdint>

#include "core/bench_time.hpp"

namespace hilbench {

class PlantSimulator;

class McuTrace {
 public:
  virtual ~McuTrace() = default;
  virtual void plant_at(BenchNs t, const PlantSimulator& plant) = 0;
  // A host byte whose stop bit completed at `landed`, on a line at `byte_time` per 10-bit frame.
  virtual void received(BenchNs landed, std::uint8_t value, BenchNs byte_time) = 0;
  // A byte the MCU sends, its stop bit complete at `release`.
  virtual void sent(BenchNs release, std::uint8_t value, BenchNs byte_time) = 0;
  // A sensor read on the modelled I²C bus, START to STOP.
  virtual void i2c_read(BenchNs begin, BenchNs end) = 0;
};

}  // namespace hilbench
