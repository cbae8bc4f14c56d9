#include "avr_twi_master.hpp"

#include <cstring>
#include <stdexcept>

#include "simavr.hpp"

namespace hilbench {

namespace {

// TWSR status codes of the master modes (ATmega328P datasheet, tables 22-3 and 22-4).
constexpr std::uint8_t kStart = 0x08, kRepeatedStart = 0x10;
constexpr std::uint8_t kSlaWAck = 0x18, kSlaWNack = 0x20, kDataSentAck = 0x28, kDataSentNack = 0x30;
constexpr std::uint8_t kSlaRAck = 0x40, kSlaRNack = 0x48, kDataReceivedAck = 0x50, kDataReceivedNack = 0x58;
constexpr std::uint8_t kNoState = 0xF8;
constexpr std::uint64_t kBytePeriods = 9;  // eight data bits and the ACK bit

avr_twi_t* find_twi(avr_t* avr) {
  for (avr_io_t* io = avr->io_port; io != nullptr; io = io->next) {
    if (io->kind != nullptr && std::strcmp(io->kind, "twi") == 0) return reinterpret_cast<avr_twi_t*>(io);  // its first member
  }
  throw std::runtime_error("this MCU has no TWI peripheral in simavr");
}

std::uint8_t bit(const avr_regbit_t& rb) { return static_cast<std::uint8_t>(1u << rb.bit); }

}  // namespace

AvrTwiMaster::AvrTwiMaster(avr_t* avr, TwiTarget& target, std::function<std::int64_t()> clock)
    : avr_(avr), twi_(find_twi(avr)), target_(target), clock_(std::move(clock)) {
  // The registers become ours: simavr's handlers are replaced, not chained (they would complete every
  // step at once). TWDR reads and TWBR are plain memory.
  const auto take = [&](avr_io_addr_t addr, avr_io_write_t write) {
    auto& io = avr_->io[AVR_DATA_TO_IO(addr)];
    io.w.c = write;
    io.w.param = this;
    io.r.c = nullptr;
    io.r.param = nullptr;
  };
  take(twi_->r_twcr, &AvrTwiMaster::on_control_write);
  take(twi_->r_twdr, &AvrTwiMaster::on_data_write);
  take(twi_->r_twsr, &AvrTwiMaster::on_status_write);
}

std::uint64_t AvrTwiMaster::scl_period_cycles() const {
  const std::uint64_t twbr = avr_->data[twi_->r_twbr];
  const std::uint64_t prescale = avr_regbit_get(avr_, twi_->twps);  // 4^TWPS
  return 16 + 2 * twbr * (std::uint64_t{1} << (2 * prescale));
}

std::int64_t AvrTwiMaster::scl_period_ns() const {
  return static_cast<std::int64_t>(static_cast<double>(scl_period_cycles()) * 1e9 / static_cast<double>(avr_->frequency) + 0.5);
}

bool AvrTwiMaster::twint() const { return avr_regbit_get(avr_, twi_->twi.raised) != 0; }

void AvrTwiMaster::on_control_write(avr_t*, std::uint16_t, std::uint8_t v, void* self) {
  static_cast<AvrTwiMaster*>(self)->control_written(v);
}

void AvrTwiMaster::on_data_write(avr_t*, std::uint16_t, std::uint8_t v, void* self) {
  auto* m = static_cast<AvrTwiMaster*>(self);
  // TWDR is writable only while TWINT is set; otherwise the write is lost and TWWC is set.
  if (m->twint()) {
    m->avr_->data[m->twi_->r_twdr] = v;
    avr_regbit_clear(m->avr_, m->twi_->twwc);
  } else {
    avr_regbit_set(m->avr_, m->twi_->twwc);
  }
}

void AvrTwiMaster::on_status_write(avr_t*, std::uint16_t, std::uint8_t v, void* self) {
  auto* m = static_cast<AvrTwiMaster*>(self);
  // Only the prescaler bits are writable; the status bits are the hardware's.
  const std::uint8_t mask = static_cast<std::uint8_t>(m->twi_->twps.mask << m->twi_->twps.bit);
  std::uint8_t& twsr = m->avr_->data[m->twi_->r_twsr];
  twsr = static_cast<std::uint8_t>((twsr & ~mask) | (v & mask));
}

std::uint64_t AvrTwiMaster::on_step_done(avr_t*, std::uint64_t, void* self) {
  static_cast<AvrTwiMaster*>(self)->step_done();
  return 0;  // one-shot
}

void AvrTwiMaster::set_status(std::uint8_t code) {
  std::uint8_t& twsr = avr_->data[twi_->r_twsr];
  twsr = static_cast<std::uint8_t>((twsr & 0x07) | (code & 0xF8));
}

void AvrTwiMaster::begin(Pending step, std::uint64_t periods) {
  pending_ = step;
  avr_cycle_timer_register(avr_, periods * scl_period_cycles(), &AvrTwiMaster::on_step_done, this);
}

void AvrTwiMaster::control_written(std::uint8_t v) {
  std::uint8_t& twcr = avr_->data[twi_->r_twcr];
  const std::uint8_t twint_bit = bit(twi_->twi.raised);
  const bool was_enabled = (twcr & bit(twi_->twen)) != 0;
  const bool clears_twint = (v & twint_bit) != 0;  // TWINT is cleared by writing a one to it
  const bool twint_set = twint();
  twcr = static_cast<std::uint8_t>((v & ~twint_bit) | (twint_set ? twint_bit : 0));
  if (clears_twint && twint_set) avr_clear_interrupt(avr_, &twi_->twi);

  if ((v & bit(twi_->twen)) == 0) {
    // Disabled: the bus is released at once, whatever was going on (also the state after a reset).
    avr_cycle_timer_cancel(avr_, &AvrTwiMaster::on_step_done, this);
    avr_clear_interrupt(avr_, &twi_->twi);
    pending_ = Pending::none;
    phase_ = Phase::idle;
    bus_owned_ = false;
    set_status(kNoState);
    return;
  }
  if (!was_enabled) {
    avr_cycle_timer_cancel(avr_, &AvrTwiMaster::on_step_done, this);  // a reset left nothing to finish
    pending_ = Pending::none;
    phase_ = Phase::idle;
    bus_owned_ = false;
  }
  if (!clears_twint || pending_ != Pending::none) return;  // TWEA or TWIE changed, or the bus is busy

  const bool start = (v & bit(twi_->twsta)) != 0;
  const bool stop = (v & bit(twi_->twsto)) != 0;
  if (stop) {
    start_after_stop_ = start;
    if (observer_) observer_->stop(clock_(), scl_period_ns());
    begin(Pending::stop, 1);
    return;
  }
  if (start) {
    start_began_ns_ = clock_();
    if (observer_) observer_->start(start_began_ns_, scl_period_ns());
    begin(Pending::start, 1);
    return;
  }
  const std::uint8_t twdr = avr_->data[twi_->r_twdr];
  next_data_valid_ = false;
  switch (phase_) {
    case Phase::started: {
      const bool reading = (twdr & 1) != 0;
      const bool ack = target_.address(twdr, start_began_ns_);
      next_status_ = reading ? (ack ? kSlaRAck : kSlaRNack) : (ack ? kSlaWAck : kSlaWNack);
      phase_ = !ack ? Phase::refused : reading ? Phase::receiving : Phase::transmitting;
      if (observer_) observer_->byte(clock_(), scl_period_ns(), twdr, ack);
      break;
    }
    case Phase::transmitting:
      next_status_ = target_.write(twdr) ? kDataSentAck : kDataSentNack;
      if (observer_) observer_->byte(clock_(), scl_period_ns(), twdr, next_status_ == kDataSentAck);
      break;
    case Phase::receiving:
      next_data_ = target_.read();
      next_data_valid_ = true;
      next_status_ = (v & bit(twi_->twea)) != 0 ? kDataReceivedAck : kDataReceivedNack;
      if (observer_) observer_->byte(clock_(), scl_period_ns(), next_data_, next_status_ == kDataReceivedAck);
      break;
    case Phase::idle:
    case Phase::refused:
      return;  // nothing to clock: the firmware should send a START or STOP first
  }
  begin(Pending::byte, kBytePeriods);
}

void AvrTwiMaster::step_done() {
  const Pending step = pending_;
  pending_ = Pending::none;
  switch (step) {
    case Pending::none:
      return;
    case Pending::start:
      set_status(bus_owned_ ? kRepeatedStart : kStart);
      bus_owned_ = true;
      phase_ = Phase::started;
      break;
    case Pending::byte:
      if (next_data_valid_) avr_->data[twi_->r_twdr] = next_data_;
      set_status(next_status_);
      break;
    case Pending::stop:
      // A STOP sets no TWINT; TWSTO clears itself once it is on the bus (Wire waits for that).
      avr_regbit_clear(avr_, twi_->twsto);
      target_.stop(clock_());
      bus_owned_ = false;
      phase_ = Phase::idle;
      set_status(kNoState);
      if (start_after_stop_) {
        start_after_stop_ = false;
        start_began_ns_ = clock_();
        if (observer_) observer_->start(start_began_ns_, scl_period_ns());
        begin(Pending::start, 1);
      }
      return;
  }
  avr_raise_interrupt(avr_, &twi_->twi);
}

}  // namespace hilbench
