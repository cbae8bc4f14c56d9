#include "firmware_trace.hpp"

#include <cstring>

#include "simavr.hpp"

namespace hilbench {

namespace {

TraceSignals signals_for(const FirmwareTraceSetup& s) {
  if (s.device_role) return TraceSignals(s.signals, {"uart", "twi", "pwm", "adc", "plant"}, {{"i2c", "the device role has the real TWI bus: group twi"}});
  const std::string no_pins = "the controller role's board has no AeroShield on its pins (that is --role device)";
  if (s.in_process) return TraceSignals(s.signals, {"uart", "i2c", "plant"}, {{"twi", no_pins}, {"pwm", no_pins}, {"adc", no_pins}});
  const std::string elsewhere = "the device is another process on the tty: give it --vcd (or use --in-process)";
  return TraceSignals(s.signals, {"uart"}, {{"twi", no_pins}, {"pwm", no_pins}, {"adc", no_pins}, {"i2c", elsewhere}, {"plant", elsewhere}});
}

}  // namespace

FirmwareTrace::FirmwareTrace(const FirmwareTraceSetup& setup, avr_t* avr, std::function<std::int64_t()> clock, const PlantSimulator* plant)
    : avr_(avr), clock_(std::move(clock)), signals_(signals_for(setup)), vcd_(setup.file, "--vcd") {
  if (signals_.has("uart")) {
    tx_.emplace(vcd_, "mcu.uart0", "tx", "tx_byte");
    rx_.emplace(vcd_, "mcu.uart0", "rx", "rx_byte");
  }
  if (setup.device_role) {
    if (signals_.has("twi")) twi_.emplace(vcd_, "mcu.twi");
    if (signals_.has("pwm")) pwm_.emplace(vcd_, "mcu", "d5");
    if (signals_.has("adc")) {
      adc_channel_ = vcd_.add_wire("mcu.adc", "channel", 8);
      adc_mv_ = vcd_.add_real("mcu.adc", "input_mv");
      avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER), &FirmwareTrace::on_adc_trigger, this);
    }
    if (signals_.has("plant") && plant != nullptr) plant_.emplace(vcd_, "plant", *plant);
  } else if (setup.in_process && plant != nullptr) {
    device_.emplace(vcd_, "device", signals_, *plant);
  }
}

void FirmwareTrace::on_adc_trigger(avr_irq_t*, std::uint32_t value, void* self) {
  auto* t = static_cast<FirmwareTrace*>(self);
  avr_adc_mux_t mux{};
  static_assert(sizeof mux == sizeof(unsigned long));
  unsigned long bits = value;
  std::memcpy(&mux, &bits, sizeof mux);
  const std::int64_t now = t->clock_();
  t->vcd_.set(*t->adc_channel_, now, mux.src);
  if (mux.kind == ADC_MUX_SINGLE && mux.src < 8) {
    // The millivolts simavr's ADC converts: the value last raised on that input (the board's knob).
    const avr_irq_t* input = avr_io_getirq(t->avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + static_cast<int>(mux.src));
    t->vcd_.set_real(*t->adc_mv_, now, static_cast<double>(input->value));
  }
}

void FirmwareTrace::uart_tx(std::int64_t t, std::uint8_t value, double baud) {
  if (tx_ && baud > 0) tx_->frame(t, value, 1e9 / baud);
}

void FirmwareTrace::uart_rx(std::int64_t t, std::uint8_t value, double baud) {
  if (rx_ && baud > 0) rx_->frame(t, value, 1e9 / baud);
}

void FirmwareTrace::pwm(std::int64_t t, std::uint8_t duty, std::int64_t period_ns) {
  if (pwm_) pwm_->change(t, duty, period_ns);
}

void FirmwareTrace::plant(std::int64_t t, const PlantSimulator& plant) {
  if (plant_) plant_->sample(t, plant);
}

void FirmwareTrace::extend(std::int64_t now) {
  if (pwm_) pwm_->extend(now);
}

void FirmwareTrace::close(std::int64_t end) {
  extend(end);
  vcd_.close(end);
}

void FirmwareTrace::add_stats(nlohmann::json& j) const {
  j["vcd_changes"] = vcd_.changes();
  j["vcd_late_changes"] = vcd_.late();
}

}  // namespace hilbench
