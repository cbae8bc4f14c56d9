#pragma once
// One emulated device, as its files describe it: the plant preset (physics), the device file
// (fixtures/devices/NAME.json: which wire protocol, which firmware, and the firmware's own settings,
// read through that firmware's declared table) and the protocol file (the bytes, shared with the
// clients). Loading checks all three, so a bad file fails here, naming the file and the key, before
// anything runs. build_device() (device.hpp) turns a spec into a running device.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faults/fault_set.hpp"
#include "firmware_kind.hpp"
#include "mcu/mcu_engine.hpp"
#include "plant/plant_definition.hpp"
#include "protocol/packet_layout.hpp"

namespace hilbench {

// How the dashboard draws the device (the device file's "dashboard" object): which picture, and which
// plant states are the angles it shows.
struct DeviceDrawing {
  std::string kind = "aeroshield";  // aeroshield (propeller pendulum), furuta (rotary pendulum), balboa (two-wheeled robot)
  std::string angle = "theta_rad";  // the angle a class watches (the pendulum, the body tilt)
  std::string arm;                  // a second angle, drawn and plotted with it (the Furuta's arm); "" none
};

struct DeviceSpec {
  PlantDefinition plant;                 // model, parameters and integrator, as loaded
  std::string device;                    // the device file's name (preset name or file stem)
  std::filesystem::path device_file;
  std::string description;
  nlohmann::json device_json;            // the device file as read (where each setting came from)
  ProtocolSpec protocol;
  const FirmwareKind* firmware = nullptr;
  std::shared_ptr<const FirmwareConfig> firmware_config;  // typed, read with the firmware's table
  UartConfig uart;                       // the engine's part of the device file
  DeviceDrawing drawing;

  // "device aeroshield (firmware aeroshield)", for messages.
  [[nodiscard]] std::string describe() const;
  [[nodiscard]] bool takes_commands() const { return !protocol.command.fields().empty(); }
  // The options this device takes beyond the universal ones (seed, boot time, baud, clock).
  [[nodiscard]] std::vector<DeviceOption> options() const;
  // The faults it has: serve's wire faults, the engine's loop-jitter fault (if it reads commands) and
  // its firmware's own.
  [[nodiscard]] std::vector<Fault> faults() const;
};

// The device file's keys the MCU engine reads ("uart"), documented like a firmware's table.
[[nodiscard]] std::vector<ConfigKeyDoc> engine_key_docs();
// The keys of a device file the device layer itself reads; the firmware's table reads the rest.
[[nodiscard]] const std::vector<std::string>& device_file_keys();

// `plant`: a preset name or a plant file path; its "device" names the device file (a preset name or a
// path relative to the plant file). ConfigError naming the file and key on any problem.
[[nodiscard]] DeviceSpec load_device_spec(const std::string& plant);
// A device file on its own (listings and documentation): everything but the plant.
[[nodiscard]] DeviceSpec load_device_file(const std::string& device);

struct DeviceSummary {
  std::string name, firmware, protocol, description;
};
[[nodiscard]] std::vector<DeviceSummary> list_devices();

}  // namespace hilbench
