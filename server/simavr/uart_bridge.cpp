#include "uart_bridge.hpp"

#include "simavr.hpp"

namespace hilbench {

UartBridge::UartBridge(avr_t* avr, char uart) : avr_(avr), uart_(uart), frame_timing_(avr, uart) {
  quiet_console();
  input_ = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_OUTPUT), &UartBridge::on_tx, this);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_OUT_XON), &UartBridge::on_xon, this);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_OUT_XOFF), &UartBridge::on_xoff, this);
}

void UartBridge::quiet_console() {
  // simavr prints a UART's output on its own stdout by default (the bytes are ours to deliver), and
  // sleeps 1 us of wall time whenever the firmware polls an idle UART's status register (which would tie
  // the simulation's speed to the host's scheduler): both off.
  std::uint32_t flags = 0;
  avr_ioctl(avr_, AVR_IOCTL_UART_GET_FLAGS(uart_), &flags);
  flags &= ~static_cast<std::uint32_t>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
  avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS(uart_), &flags);
}

void UartBridge::after_reset() {
  quiet_console();
  xon_ = true;
  tx_since_reset_ = false;
}

void UartBridge::on_tx(avr_irq_t* irq, std::uint32_t value, void* self) {
  (void)irq;
  auto* b = static_cast<UartBridge*>(self);
  b->tx_.push_back({static_cast<std::uint8_t>(value), b->clock_ ? b->clock_() : 0});
  ++b->tx_total_;
  b->tx_since_reset_ = true;
}

void UartBridge::on_xon(avr_irq_t* irq, std::uint32_t value, void* self) {
  (void)irq, (void)value;
  static_cast<UartBridge*>(self)->xon_ = true;
}

void UartBridge::on_xoff(avr_irq_t* irq, std::uint32_t value, void* self) {
  (void)irq, (void)value;
  static_cast<UartBridge*>(self)->xon_ = false;
}

std::int64_t UartBridge::feed(std::int64_t now_ns) {
  while (!rx_.empty() && rx_.front().t_ns <= now_ns && xon_) {
    const std::uint8_t byte = rx_.front().value;
    rx_.pop_front();
    ++rx_total_;
    if (rx_observer_) rx_observer_(byte, now_ns);
    avr_raise_irq(input_, byte);
  }
  return rx_.empty() ? -1 : rx_.front().t_ns;
}

std::vector<TimedByte> UartBridge::take_tx() {
  std::vector<TimedByte> out;
  out.swap(tx_);
  return out;
}

}  // namespace hilbench
