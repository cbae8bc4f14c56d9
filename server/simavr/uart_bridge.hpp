#pragma once
// UART0 of the simulated AVR as a byte stream: what the firmware transmits is collected with its
// simulated time, and host bytes are fed to the receiver when simavr's input FIFO has room (its XON/XOFF
// IRQs), each no earlier than its arrival time. simavr itself spaces received bytes at the firmware's
// baud rate (10 bits per byte), so a byte fed at t is in UDR one byte time later, as on a wire.
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "uart_frame_timing.hpp"

struct avr_t;
struct avr_irq_t;

namespace hilbench {

struct TimedByte {
  std::uint8_t value = 0;
  std::int64_t t_ns = 0;  // simulated time
};

class UartBridge {
 public:
  explicit UartBridge(avr_t* avr, char uart = '0');

  // Host → firmware: queued, fed in order once `t_ns` is reached.
  void push_rx(std::uint8_t byte, std::int64_t t_ns) { rx_.push_back({byte, t_ns}); }
  // Feeds every queued byte due at `now_ns` that the FIFO accepts. Returns the next due time (or -1).
  std::int64_t feed(std::int64_t now_ns);
  void clear_rx() { rx_.clear(); }
  [[nodiscard]] bool rx_pending() const { return !rx_.empty(); }
  [[nodiscard]] bool accepting() const { return xon_; }  // simavr's receiver FIFO has room

  // Firmware → host: bytes transmitted since the last call, with the simulated time they were sent.
  std::vector<TimedByte> take_tx();
  // Where the time stamps of transmitted bytes come from (the runner's simulated clock).
  void set_clock(std::function<std::int64_t()> clock) { clock_ = std::move(clock); }
  // --vcd: told of each byte as it enters the receiver (its frame starts on the RX pin then).
  void set_rx_observer(std::function<void(std::uint8_t, std::int64_t)> observer) { rx_observer_ = std::move(observer); }
  // After the reset line: simavr restores the UART's defaults (console echo on, FIFO empty).
  void after_reset();

  [[nodiscard]] double baud() const { return frame_timing_.baud(); }  // the firmware's UART speed now
  // One frame on the wire at that speed and framing (start, data, parity, stop bits), ns.
  [[nodiscard]] std::int64_t frame_ns() const {
    return static_cast<std::int64_t>(static_cast<double>(frame_timing_.frame_bits()) * 1e9 / frame_timing_.baud() + 0.5);
  }
  [[nodiscard]] bool receiver_enabled() const { return frame_timing_.receiver_enabled(); }
  [[nodiscard]] std::uint64_t tx_bytes() const { return tx_total_; }
  [[nodiscard]] std::uint64_t rx_bytes() const { return rx_total_; }
  [[nodiscard]] bool transmitted_since_reset() const { return tx_since_reset_; }

 private:
  static void on_tx(avr_irq_t* irq, std::uint32_t value, void* self);
  static void on_xon(avr_irq_t* irq, std::uint32_t value, void* self);
  static void on_xoff(avr_irq_t* irq, std::uint32_t value, void* self);

  void quiet_console();

  avr_t* avr_;
  char uart_;
  UartFrameTiming frame_timing_;  // corrects simavr's frame time (no phantom parity bit)
  avr_irq_t* input_ = nullptr;
  std::function<std::int64_t()> clock_;
  std::function<void(std::uint8_t, std::int64_t)> rx_observer_;
  bool xon_ = true;
  std::deque<TimedByte> rx_;
  std::vector<TimedByte> tx_;
  std::uint64_t tx_total_ = 0;
  std::uint64_t rx_total_ = 0;
  bool tx_since_reset_ = false;
};

}  // namespace hilbench
