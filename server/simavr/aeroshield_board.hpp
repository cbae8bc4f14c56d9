#pragma once
// The AeroShield's wiring around the simulated Uno (docs/reference/aeroshield-mcu.md sections 3 and 4): the AS5600 on
// the TWI bus at 0x36 with the magnet turning with the pendulum, the motor driver on D5 (Timer0 OC0B),
// the potentiometer's wiper on A3 (ADC3). The board's numbers (magnet mounting, full-scale motor voltage,
// the knob at power-on) and their conversions are emulated/aeroshield_hardware's, read from the same
// device file `hilbench serve` uses, so the two benches wire the same board.
#include <cstdint>
#include <memory>

#include "as5600_twi_slave.hpp"
#include "avr_machine.hpp"
#include "avr_twi_master.hpp"
#include "emulated/aeroshield_hardware.hpp"
#include "plant/plant_simulator.hpp"
#include "plant/sensors/as5600.hpp"
#include "simavr_board.hpp"

namespace hilbench {

class AeroShieldBoard final : public SimavrBoard {
 public:
  // Throws ConfigError when the MCU is not pin-compatible with the Uno's ATmega328P.
  AeroShieldBoard(AvrMachine& machine, PlantSimulator& plant, const AeroShieldHardware& hardware);

  // A change of the D5 output (duty, or the pin's plain level) advances the plant to this instant and
  // sets its motor voltage.
  void after_step() override {
    const std::uint8_t* d = data_;
    const std::uint8_t key[4] = {d[kTccr0a], d[kOcr0b], d[kPortd], d[kDdrd]};
    if (key[0] != last_[0] || key[1] != last_[1] || key[2] != last_[2] || key[3] != last_[3]) d5_changed(key);
  }
  // "pot": the knob, 0..100 %: the wiper voltage on A3.
  bool set_board_input(const std::string& name, double value) override;
  void add_stats(nlohmann::json& stats) const override;
  void attach_trace(FirmwareTrace& trace) override;

  [[nodiscard]] std::uint8_t pwm() const { return pwm_; }
  [[nodiscard]] const As5600& sensor() const { return sensor_; }

 private:
  // ATmega328P data-space addresses (the MCUs the constructor accepts share them).
  static constexpr std::size_t kDdrd = 0x2A, kPortd = 0x2B, kTccr0a = 0x44, kTccr0b = 0x45, kOcr0b = 0x48;
  [[nodiscard]] std::int64_t pwm_period_ns() const;  // Timer0's PWM period as configured now
  void d5_changed(const std::uint8_t key[4]);
  void latch_magnet();
  void set_potentiometer(double percent);

  AvrMachine& machine_;
  PlantSimulator& plant_;
  AeroShieldHardware hardware_;
  const std::uint8_t* data_;
  std::uint8_t last_[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  As5600 sensor_;
  std::unique_ptr<As5600TwiSlave> twi_;
  std::unique_ptr<AvrTwiMaster> bus_;  // the MCU's TWI, timed on the bus, driving twi_
  std::uint8_t pwm_ = 0;
  std::uint64_t pwm_changes_ = 0;
  FirmwareTrace* trace_ = nullptr;
};

}  // namespace hilbench
