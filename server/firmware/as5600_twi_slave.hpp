#pragma once
// The AS5600 register model (plant/sensors/as5600) on simavr's TWI bus: the AVR's TWI master messages
// (START with the address byte, data written, data requested, STOP) become the model's i2c_* calls, and
// its ACK/NACK and data bytes go back to the master. The same class serves the protocol-level emulation,
// so the firmware in simavr and `hilbench serve` cannot disagree about the sensor.
#include <cstdint>
#include <functional>

#include "plant/sensors/as5600.hpp"

struct avr_t;
struct avr_irq_t;

namespace hilbench {

class As5600TwiSlave {
 public:
  // `before_read` runs at the START of every read transaction addressed to the sensor: the moment the
  // caller latches the magnet angle from the plant. `clock` is simulated time in ns (for the timing stats).
  As5600TwiSlave(avr_t* avr, As5600& sensor, std::function<void()> before_read, std::function<std::int64_t()> clock);

  [[nodiscard]] std::uint64_t transactions() const { return transactions_; }
  [[nodiscard]] std::uint64_t nacks() const { return nacks_; }

  // A register read as the firmware does it: a write of the address pointer, then a read transaction.
  // Timed on the bus from the pointer write's START to the read's STOP (what an oscilloscope on SDA/SCL
  // shows); for the benchmark against the seed's 546.3 us.
  struct ReadTiming {
    std::uint64_t count = 0;
    double sum_us = 0, min_us = 0, max_us = 0;
    [[nodiscard]] double mean_us() const { return count > 0 ? sum_us / static_cast<double>(count) : 0.0; }
  };
  [[nodiscard]] const ReadTiming& read_timing() const { return read_timing_; }

 private:
  static void on_master(avr_irq_t* irq, std::uint32_t value, void* self);
  void handle(std::uint32_t value);
  void reply(std::uint8_t condition, std::uint8_t address, std::uint8_t data);

  As5600& sensor_;
  std::function<void()> before_read_;
  std::function<std::int64_t()> clock_;
  std::int64_t pointer_write_at_ = -1;  // START of the last pointer write, -1 when none is pending
  std::int64_t read_began_at_ = -1;     // the read being timed
  ReadTiming read_timing_;
  avr_irq_t* to_master_ = nullptr;
  bool selected_ = false;
  std::uint64_t transactions_ = 0;
  std::uint64_t nacks_ = 0;
};

}  // namespace hilbench
