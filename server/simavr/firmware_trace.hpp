#pragma once
// `hilbench firmware --vcd FILE [--vcd-signals LIST]`: the simulated MCU's pins and buses and the
// plant in one VCD on simavr's clock. Groups by role:
//   device:      uart (UART0 TX/RX lines and bytes), twi (SDA/SCL, bytes, the AS5600 register and
//                value), pwm (D5 and its duty), adc (the channel converted and its input in mV), plant
//   controller:  uart; with --in-process also i2c (the device's modelled read window), the device's
//                own UART lines under "device.uart", and plant
// Names: mcu.uart0.tx, mcu.uart0.tx_byte, mcu.twi.sda, mcu.twi.as5600.value, mcu.d5, mcu.adc.input_mv,
// plant.theta_rad, ... (docs/firmware.md).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "plant/plant_simulator.hpp"
#include "pwm_pin_trace.hpp"
#include "trace/modelled_device_trace.hpp"
#include "trace/plant_trace.hpp"
#include "trace/trace_signals.hpp"
#include "trace/uart_line_trace.hpp"
#include "trace/vcd_writer.hpp"
#include "twi_line_trace.hpp"

struct avr_t;
struct avr_irq_t;

namespace hilbench {

struct FirmwareTraceSetup {
  std::string file, signals;
  bool device_role = true;
  bool in_process = false;
};

class FirmwareTrace {
 public:
  // `plant`: the board's (device role) or the in-process device's; null for a controller on a tty.
  FirmwareTrace(const FirmwareTraceSetup& setup, avr_t* avr, std::function<std::int64_t()> clock, const PlantSimulator* plant);
  FirmwareTrace(const FirmwareTrace&) = delete;
  FirmwareTrace& operator=(const FirmwareTrace&) = delete;

  // The firmware's UART0: a byte it wrote at t (its frame starts then), a byte entering its receiver.
  void uart_tx(std::int64_t t_ns, std::uint8_t value, double baud);
  void uart_rx(std::int64_t t_ns, std::uint8_t value, double baud);
  [[nodiscard]] TwiBusObserver* twi() { return twi_ ? &*twi_ : nullptr; }
  void pwm(std::int64_t t_ns, std::uint8_t duty, std::int64_t period_ns);
  void plant(std::int64_t t_ns, const PlantSimulator& plant);
  [[nodiscard]] McuTrace* device() { return device_ ? &*device_ : nullptr; }

  void extend(std::int64_t now_ns);  // waveforms of held outputs up to the present
  void close(std::int64_t end_ns);
  void add_stats(nlohmann::json& j) const;

 private:
  static void on_adc_trigger(avr_irq_t* irq, std::uint32_t value, void* self);

  avr_t* avr_;
  std::function<std::int64_t()> clock_;
  TraceSignals signals_;
  VcdWriter vcd_;
  std::optional<UartLineTrace> tx_, rx_;
  std::optional<TwiLineTrace> twi_;
  std::optional<PwmPinTrace> pwm_;
  std::optional<VcdWriter::Id> adc_channel_, adc_mv_;
  std::optional<PlantTrace> plant_;
  std::optional<ModelledDeviceTrace> device_;
};

}  // namespace hilbench
