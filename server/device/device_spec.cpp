#include "device_spec.hpp"

#include <algorithm>

#include "core/config_error.hpp"
#include "core/fixtures_path.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"

namespace hilbench {

namespace {

const ConfigTable<DeviceDrawing> kDrawingTable{{
    {"dashboard", "drawing", &DeviceDrawing::kind, -INFINITY, INFINITY, "", "the picture the dashboard draws", "aeroshield|furuta|balboa"},
    {"dashboard", "angle", &DeviceDrawing::angle, -INFINITY, INFINITY, "", "the plant state shown as the device's angle"},
    {"dashboard", "arm", &DeviceDrawing::arm, -INFINITY, INFINITY, "", "a second angle drawn and plotted with it (none: \"\")"},
}};

const ConfigTable<UartConfig> kUartTable{{
    {"uart", "rx_buffer_size", &UartConfig::rx_buffer_size, 2, 65536, "bytes", "HardwareSerial's receive ring buffer"},
    {"uart", "tx_buffer_size", &UartConfig::tx_buffer_size, 2, 65536, "bytes", "HardwareSerial's transmit ring buffer"},
    {"uart", "loop_period_us", &UartConfig::loop_period_us, 0, kConfigMax, "us",
     "one pass of loop(): a command landing just after a poll waits for the next (the poll delay is uniform over it)"},
}};

// A device named from a plant file: a preset name, or a path relative to the plant file.
std::string resolve_device_name(const std::string& device, const std::filesystem::path& plant_file) {
  const bool path = device.find('/') != std::string::npos || device.ends_with(".json");
  if (!path || std::filesystem::path(device).is_absolute()) return device;
  return (plant_file.parent_path() / device).lexically_normal().string();
}

}  // namespace

std::vector<ConfigKeyDoc> engine_key_docs() { return kUartTable.docs(); }

const std::vector<std::string>& device_file_keys() {
  static const std::vector<std::string> keys{"description", "protocol", "firmware", "uart", "dashboard"};
  return keys;
}

std::string DeviceSpec::describe() const { return "device " + device + " (firmware " + firmware->name + ")"; }

std::vector<DeviceOption> DeviceSpec::options() const {
  std::vector<DeviceOption> out = firmware->options;
  if (takes_commands()) out.push_back(DeviceOption::loop_jitter);
  // Only a board whose host open resets it (the Uno's DTR auto-reset) can be told not to.
  if (firmware->resets_on_host_open(*firmware_config)) out.push_back(DeviceOption::reset_on_open);
  return out;
}

std::vector<Fault> DeviceSpec::faults() const {
  std::vector<Fault> out = wire_faults();
  if (takes_commands()) out.push_back(Fault::loop_jitter);
  for (const Fault f : firmware->faults) out.push_back(f);
  return out;
}

DeviceSpec load_device_file(const std::string& device) {
  const FixtureFile found = locate_fixture("device", "devices", device);
  DeviceSpec spec;
  spec.device = found.name;
  spec.device_file = found.file;
  spec.device_json = read_json_file(found.file);
  const nlohmann::json& file = spec.device_json;
  const std::string where = found.file.string() + ":";
  require_object(file, found.file.string());
  if (file.contains("description")) spec.description = require_string(file, "description", where);
  const std::string firmware = require_string(file, "firmware", where);
  spec.firmware = FirmwareRegistry::instance().find(firmware);
  if (spec.firmware == nullptr) {
    throw ConfigError(key_path(where, "firmware") + ": unknown firmware \"" + firmware + "\" (known: " + FirmwareRegistry::instance().known() + ")");
  }
  // The firmware's table reads every key but the device layer's own (and refuses unknown ones).
  spec.firmware_config = spec.firmware->read_config(file, device_file_keys(), where);
  if (file.contains("uart")) spec.uart = kUartTable.read(nlohmann::json{{"uart", file.at("uart")}}, {}, where);
  if (file.contains("dashboard")) spec.drawing = kDrawingTable.read(nlohmann::json{{"dashboard", file.at("dashboard")}}, {}, where);
  const std::string protocol = require_string(file, "protocol", where);
  try {
    spec.protocol = load_protocol(resolve_device_name(protocol, found.file));
  } catch (const ConfigError& e) {
    throw ConfigError(key_path(where, "protocol") + ": " + e.what());
  }
  if (spec.takes_commands() != spec.firmware->takes_commands) {
    throw ConfigError(key_path(where, "protocol") + ": protocol '" + spec.protocol.name + "' " +
                      (spec.takes_commands() ? "has a command, but firmware " + firmware + " reads none"
                                             : "has no command (\"command\": null), but firmware " + firmware + " reads one"));
  }
  return spec;
}

DeviceSpec load_device_spec(const std::string& plant) {
  PlantDefinition definition = load_plant(plant);
  DeviceSpec spec;
  try {
    spec = load_device_file(resolve_device_name(definition.device, definition.file));
  } catch (const ConfigError& e) {
    throw ConfigError(definition.file.string() + ": device: " + e.what());
  }
  // The drawing's angles must be states of this plant (a device file can serve several presets).
  const auto states = definition.model->state_specs();
  for (const std::string* name : {&spec.drawing.angle, &spec.drawing.arm}) {
    if (name->empty()) continue;
    if (index_of_signal(states, *name) >= states.size()) {
      throw ConfigError(spec.device_file.string() + ": dashboard: '" + *name + "' is not a state of plant " + definition.name +
                        " (its states: " + join(states, [](const SignalSpec& s) { return s.name; }) + ")");
    }
  }
  spec.plant = std::move(definition);
  return spec;
}

std::vector<DeviceSummary> list_devices() {
  std::vector<DeviceSummary> out;
  for (const std::string& name : preset_names("devices")) {
    const DeviceSpec spec = load_device_file(name);
    out.push_back({spec.device, spec.firmware->name, spec.protocol.name, spec.description});
  }
  return out;
}

}  // namespace hilbench
