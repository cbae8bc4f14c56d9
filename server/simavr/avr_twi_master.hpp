#pragma once
// The ATmega's TWI in master mode, timed on the bus. simavr 1.6 (Debian's libsimavr) completes most TWI
// steps at once and the rest after a fixed 9 µs ("one twi cycle == one usec", its own comment), so an
// AS5600 angle read took 88 µs against the 546 µs the seed measured with an oscilloscope. This model takes
// over the TWI registers of simavr's peripheral (TWCR, TWDR, TWSR; it keeps simavr's TWI interrupt vector)
// and completes each step after its time at the configured bit rate, SCL = F_CPU / (16 + 2·TWBR·4^TWPS):
// a START, repeated START or STOP one SCL period, an address or data byte with its ACK nine. The status
// codes, TWINT, TWSTO and TWWC follow the datasheet (ATmega328P §22.6-22.7). Slave mode is not modelled
// (the AeroShield's MCU is the bus master).
#include <cstdint>
#include <functional>

#include "twi_target.hpp"

struct avr_t;
struct avr_twi_t;

namespace hilbench {

// What a logic analyser on SDA/SCL would see, step by step (--vcd): each step begins at t_ns and lasts
// one SCL period (`period_ns`) for a START or STOP, nine for a byte with its ACK bit.
class TwiBusObserver {
 public:
  virtual ~TwiBusObserver() = default;
  virtual void start(std::int64_t t_ns, std::int64_t period_ns) = 0;
  virtual void byte(std::int64_t t_ns, std::int64_t period_ns, std::uint8_t value, bool ack) = 0;
  virtual void stop(std::int64_t t_ns, std::int64_t period_ns) = 0;
};

class AvrTwiMaster {
 public:
  // Takes over the registers of the MCU's first TWI; `clock` is simulated time in ns.
  AvrTwiMaster(avr_t* avr, TwiTarget& target, std::function<std::int64_t()> clock);
  AvrTwiMaster(const AvrTwiMaster&) = delete;
  AvrTwiMaster& operator=(const AvrTwiMaster&) = delete;

  [[nodiscard]] std::uint64_t scl_period_cycles() const;
  void set_observer(TwiBusObserver* observer) { observer_ = observer; }

 private:
  enum class Phase { idle, started, transmitting, receiving, refused };  // after START: TWDR holds SLA+R/W
  enum class Pending { none, start, byte, stop };

  static void on_control_write(avr_t* avr, std::uint16_t addr, std::uint8_t v, void* self);
  static void on_data_write(avr_t* avr, std::uint16_t addr, std::uint8_t v, void* self);
  static void on_status_write(avr_t* avr, std::uint16_t addr, std::uint8_t v, void* self);
  static std::uint64_t on_step_done(avr_t* avr, std::uint64_t when, void* self);

  void control_written(std::uint8_t v);
  void begin(Pending step, std::uint64_t periods);
  void step_done();
  void set_status(std::uint8_t code);
  [[nodiscard]] std::int64_t scl_period_ns() const;
  [[nodiscard]] bool twint() const;

  avr_t* avr_;
  avr_twi_t* twi_;
  TwiTarget& target_;
  std::function<std::int64_t()> clock_;
  TwiBusObserver* observer_ = nullptr;
  Phase phase_ = Phase::idle;
  Pending pending_ = Pending::none;
  bool bus_owned_ = false;        // a START was sent and no STOP since: the next START is a repeated one
  bool start_after_stop_ = false; // TWSTA and TWSTO written together: STOP, then START
  std::uint8_t next_status_ = 0, next_data_ = 0;
  bool next_data_valid_ = false;
  std::int64_t start_began_ns_ = 0;
};

}  // namespace hilbench
