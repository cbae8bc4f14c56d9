#pragma once
// A board around the simulated MCU for `hilbench firmware --role device`: the device's sensors and
// actuators wired to the MCU's pins and buses, and to the plant. Which board is the device's firmware
// kind's: the AeroShield's Uno board for firmware "aeroshield"; a device without one is refused by name.
// One file per board, registered like the firmware emulations.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "avr_machine.hpp"
#include "core/registry.hpp"
#include "device/device_spec.hpp"
#include "plant/plant_simulator.hpp"

namespace hilbench {

class FirmwareTrace;

class SimavrBoard {
 public:
  virtual ~SimavrBoard() = default;
  // Called after every instruction: the board watches its outputs (a PWM pin) and acts on the plant.
  virtual void after_step() = 0;
  // A person at the board (the knob), as the device's board inputs; false if it has no such input.
  virtual bool set_board_input(const std::string& name, double value) = 0;
  // Its part of the `stopped` line (bus timing, actuator changes, the plant's angle).
  virtual void add_stats(nlohmann::json& stats) const = 0;
  // --vcd: the board reports its pins, buses and the plant to the trace from now on.
  virtual void attach_trace(FirmwareTrace& trace) = 0;
};

struct SimavrBoardKind {
  static constexpr std::string_view registry_kind = "simavr board";
  std::string name;  // the device firmware kind it stands in for
  std::string summary;
  std::function<std::unique_ptr<SimavrBoard>(AvrMachine&, PlantSimulator&, const DeviceSpec&)> create;
};

using SimavrBoardRegistry = Registry<SimavrBoardKind>;

}  // namespace hilbench
