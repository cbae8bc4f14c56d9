#include "as5600_twi_slave.hpp"

#include <algorithm>

#include "simavr.hpp"

namespace hilbench {

As5600TwiSlave::As5600TwiSlave(avr_t* avr, As5600& sensor, std::function<void()> before_read,
                               std::function<std::int64_t()> clock)
    : sensor_(sensor), before_read_(std::move(before_read)), clock_(std::move(clock)) {
  to_master_ = avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), &As5600TwiSlave::on_master, this);
}

void As5600TwiSlave::on_master(avr_irq_t* irq, std::uint32_t value, void* self) {
  (void)irq;
  static_cast<As5600TwiSlave*>(self)->handle(value);
}

void As5600TwiSlave::reply(std::uint8_t condition, std::uint8_t address, std::uint8_t data) {
  avr_raise_irq(to_master_, avr_twi_irq_msg(condition, address, data));
}

void As5600TwiSlave::handle(std::uint32_t value) {
  avr_twi_msg_irq_t msg;
  msg.u.v = value;
  const auto condition = static_cast<std::uint8_t>(msg.u.twi.msg);
  const auto address = static_cast<std::uint8_t>(msg.u.twi.addr);
  const auto data = static_cast<std::uint8_t>(msg.u.twi.data);

  if ((condition & TWI_COND_STOP) != 0) {
    sensor_.i2c_stop();
    selected_ = false;
    if (read_began_at_ >= 0) {
      const double us = static_cast<double>(clock_() - read_began_at_) * 1e-3;
      auto& r = read_timing_;
      r.min_us = r.count == 0 ? us : std::min(r.min_us, us);
      r.max_us = r.count == 0 ? us : std::max(r.max_us, us);
      r.sum_us += us;
      ++r.count;
      read_began_at_ = -1;
      pointer_write_at_ = -1;
    }
  }
  if ((condition & TWI_COND_START) != 0) {
    // simavr sends START together with the address byte (SLA+R/W). No reply is a NACK.
    sensor_.i2c_start();
    const bool reading = (address & 1) != 0;
    const bool ours = (address >> 1) == As5600::kI2cAddress;
    if (ours && !reading) pointer_write_at_ = clock_();
    if (ours && reading) {
      read_began_at_ = pointer_write_at_ >= 0 ? pointer_write_at_ : clock_();
      if (before_read_) before_read_();
    }
    selected_ = sensor_.i2c_write(address);
    if (selected_) {
      ++transactions_;
      reply(TWI_COND_ACK, address, 1);
    }
    return;
  }
  if (!selected_) return;
  if ((condition & TWI_COND_WRITE) != 0) {
    const bool ack = sensor_.i2c_write(data);
    if (!ack) ++nacks_;
    reply(TWI_COND_ACK, address, ack ? 1 : 0);
  }
  if ((condition & TWI_COND_READ) != 0) reply(TWI_COND_READ, address, sensor_.i2c_read());
}

}  // namespace hilbench
