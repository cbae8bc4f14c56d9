#pragma once
// What a firmware emulation declares about itself, once, in its own file (ArduPilot SITL's one file per
// simulated device): its configuration keys (a ConfigTable), the device options and the faults it
// honours, and how to build it. The device layer reads the device file through the table, refuses any
// option or fault the firmware did not declare, and builds it; adding a firmware is adding a file.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "config_table.hpp"
#include "core/registry.hpp"
#include "device_options.hpp"
#include "faults/fault_set.hpp"
#include "protocol/packet_layout.hpp"

namespace hilbench {

class DeviceFirmware;

// A firmware's typed configuration, read from its device file (each firmware derives its own).
struct FirmwareConfig {
  virtual ~FirmwareConfig() = default;
};

// What the factory gets: the wire format, the configuration read with the firmware's table, and the
// user's overrides of the options it declared (the others are refused before it is called).
struct FirmwareSetup {
  const ProtocolSpec& protocol;
  const FirmwareConfig& config;
  const DeviceOptions& options;
  const nlohmann::json& file;  // the device file as read (to say where an effective setting came from)
  std::string where;           // "FILE:" of the device file, for messages about a config that does not fit the protocol

  // A setting's source: `flag` when the user gave it, else the device file when it has section.key, else
  // "built-in" (the firmware's default).
  [[nodiscard]] std::string source(bool given, const std::string& flag, const char* section, const char* key) const;
};

struct FirmwareKind {
  static constexpr std::string_view registry_kind = "firmware";
  std::string name;      // a device file's "firmware"
  std::string summary;   // one line for `hilbench devices`
  std::vector<DeviceOption> options;  // the option overrides it honours (beyond the engine's own)
  std::vector<Fault> faults;          // the faults it implements (sensor, actuator, timing; the wire faults are serve's)
  bool takes_commands = true;         // false: its protocol has no command (the sketch never reads serial)
  std::function<bool(const FirmwareConfig&)> resets_on_host_open;
  std::function<std::unique_ptr<FirmwareConfig>(const nlohmann::json& file, const std::vector<std::string>& reserved,
                                                const std::string& where)>
      read_config;
  std::function<std::vector<ConfigKeyDoc>()> config_docs;
  std::function<std::unique_ptr<DeviceFirmware>(const FirmwareSetup&)> create;
};

using FirmwareRegistry = Registry<FirmwareKind>;

// One firmware file's declaration, typed by its config struct (which derives from FirmwareConfig).
template <typename Config>
struct FirmwareDeclaration {
  std::string name;
  std::string summary;
  const ConfigTable<Config>& table;
  std::vector<DeviceOption> options = {};
  std::vector<Fault> faults = {};
  bool takes_commands = true;
  std::function<bool(const Config&)> resets_on_host_open = [](const Config&) { return true; };  // an Uno's DTR auto-reset
  std::function<std::unique_ptr<DeviceFirmware>(const Config&, const FirmwareSetup&)> create;
};

template <typename Config>
FirmwareKind firmware_kind(FirmwareDeclaration<Config> d) {
  FirmwareKind kind;
  kind.name = std::move(d.name);
  kind.summary = std::move(d.summary);
  kind.options = std::move(d.options);
  kind.faults = std::move(d.faults);
  kind.takes_commands = d.takes_commands;
  kind.resets_on_host_open = [resets = std::move(d.resets_on_host_open)](const FirmwareConfig& c) {
    return resets(dynamic_cast<const Config&>(c));
  };
  const ConfigTable<Config>* table = &d.table;
  kind.read_config = [table](const nlohmann::json& file, const std::vector<std::string>& reserved, const std::string& where) {
    return std::unique_ptr<FirmwareConfig>(std::make_unique<Config>(table->read(file, reserved, where)));
  };
  kind.config_docs = [table] { return table->docs(); };
  kind.create = [create = std::move(d.create)](const FirmwareSetup& setup) {
    return create(dynamic_cast<const Config&>(setup.config), setup);
  };
  return kind;
}

}  // namespace hilbench
