#include "aeroshield_board.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>

#include "core/config_error.hpp"
#include "emulated/aeroshield_firmware.hpp"
#include "firmware_trace.hpp"
#include "simavr.hpp"

namespace hilbench {

namespace {

// The MCUs with the Uno's pinout for this board: OC0B on PD5, ADC3 on PC3, the TWI pins, and the same
// data-space addresses for the registers the board watches.
constexpr std::array<std::string_view, 5> kUnoCompatible{"atmega328p", "atmega328", "atmega168", "atmega168p", "atmega88"};

HILBENCH_REGISTRATION = SimavrBoardRegistry::instance().add({
    "aeroshield",
    "the AeroShield around an Uno: AS5600 at 0x36 on TWI, motor on D5 (OC0B), potentiometer on A3",
    [](AvrMachine& machine, PlantSimulator& plant, const DeviceSpec& spec) -> std::unique_ptr<SimavrBoard> {
      const auto& config = dynamic_cast<const AeroShieldConfig&>(*spec.firmware_config);
      return std::make_unique<AeroShieldBoard>(machine, plant, static_cast<const AeroShieldHardware&>(config));
    },
});

}  // namespace

AeroShieldBoard::AeroShieldBoard(AvrMachine& machine, PlantSimulator& plant, const AeroShieldHardware& hardware)
    : machine_(machine), plant_(plant), hardware_(hardware), data_(machine.avr()->data) {
  const std::string& mcu = machine.mcu();
  if (std::find(kUnoCompatible.begin(), kUnoCompatible.end(), mcu) == kUnoCompatible.end()) {
    throw ConfigError("--role device: the AeroShield is wired for an Uno's ATmega328P (D5 = OC0B, A3, TWI); --mcu " + mcu +
                      " does not have those pins there");
  }
  twi_ = std::make_unique<As5600TwiSlave>(sensor_, [this] { latch_magnet(); });
  bus_ = std::make_unique<AvrTwiMaster>(machine.avr(), *twi_, [this] { return machine_.now_ns(); });
  set_potentiometer(hardware_.potentiometer_percent);
  latch_magnet();
}

bool AeroShieldBoard::set_board_input(const std::string& name, double value) {
  if (name != "pot") return false;
  set_potentiometer(value);
  return true;
}

void AeroShieldBoard::set_potentiometer(double percent) {
  // The 10-bit count the protocol-level emulation reads for this knob position, turned into the wiper
  // voltage that simavr's ADC (count = mV · 1023 / AVCC) reads as exactly that count.
  const double counts = AeroShieldHardware::adc_count(percent);
  const auto avcc = static_cast<std::uint32_t>(machine_.avr()->avcc);
  auto mv = static_cast<std::uint32_t>(std::ceil(counts * avcc / 1023.0));
  while (mv > 0 && (mv - 1) * 1023u / avcc >= counts) --mv;
  while (mv * 1023u / avcc < counts) ++mv;
  avr_raise_irq(avr_io_getirq(machine_.avr(), AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC3), mv);
}

void AeroShieldBoard::add_stats(nlohmann::json& j) const {
  const auto& r = twi_->read_timing();
  j["i2c_reads"] = r.count;
  j["i2c_read_us_mean"] = r.mean_us();
  j["i2c_read_us_min"] = r.min_us;
  j["i2c_read_us_max"] = r.max_us;
  j["i2c_transactions"] = twi_->transactions();
  j["pwm"] = pwm_;
  j["pwm_changes"] = pwm_changes_;
  j["theta_rad"] = plant_.state()[0];
}

void AeroShieldBoard::attach_trace(FirmwareTrace& trace) {
  trace_ = &trace;
  if (TwiBusObserver* twi = trace.twi()) bus_->set_observer(twi);
  trace.plant(machine_.now_ns(), plant_);
}

std::int64_t AeroShieldBoard::pwm_period_ns() const {
  // Timer0: CS02..0 select the prescaler; fast PWM counts 256 ticks a period, phase-correct 510.
  static constexpr std::array<std::uint32_t, 8> kPrescale{0, 1, 8, 64, 256, 1024, 0, 0};
  const std::uint32_t prescale = kPrescale[data_[kTccr0b] & 7u];
  if (prescale == 0) return 0;  // stopped, or clocked from T0 (not modelled)
  const std::uint32_t wgm = data_[kTccr0a] & 3u;
  const std::uint64_t ticks = wgm == 1 ? 510 : 256;
  return static_cast<std::int64_t>(ticks * prescale * 1'000'000'000ULL / machine_.frequency());
}

void AeroShieldBoard::d5_changed(const std::uint8_t key[4]) {
  for (int i = 0; i < 4; ++i) last_[i] = key[i];
  constexpr std::uint8_t pin = 1u << 5;   // PD5
  constexpr std::uint8_t com0b1 = 1u << 5, com0b0 = 1u << 4;
  std::uint8_t pwm = 0;
  if ((key[3] & pin) == 0) {
    pwm = 0;  // D5 an input: the driver's input floats to off (as after reset)
  } else if ((key[0] & com0b1) != 0) {
    // Fast PWM on OC0B: the duty analogWrite() asked for, mean-value (976 Hz is far above the plant's poles).
    pwm = (key[0] & com0b0) != 0 ? static_cast<std::uint8_t>(255 - key[1]) : key[1];
  } else {
    pwm = (key[2] & pin) != 0 ? 255 : 0;  // analogWrite(0 / 255) is a plain digitalWrite
  }
  if (pwm == pwm_ && pwm_changes_ > 0) return;
  pwm_ = pwm;
  ++pwm_changes_;
  // The support library's RMS voltage mapping, as `hilbench serve` applies it.
  const double u = hardware_.motor_vrms(pwm);
  plant_.advance_to(std::max(plant_.time(), static_cast<double>(machine_.now_ns()) * 1e-9));
  plant_.set_inputs(std::span<const double>(&u, 1));
  if (trace_) {
    trace_->pwm(machine_.now_ns(), pwm, pwm_period_ns());
    trace_->plant(machine_.now_ns(), plant_);
  }
}

void AeroShieldBoard::latch_magnet() {
  plant_.advance_to(std::max(plant_.time(), static_cast<double>(machine_.now_ns()) * 1e-9));
  sensor_.set_magnet_angle(hardware_.magnet_angle_rad(plant_.state()[0]));
  if (trace_) trace_->plant(machine_.now_ns(), plant_);
}

}  // namespace hilbench
