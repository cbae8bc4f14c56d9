// hilbench devices: list the device files (fixtures/devices), or show one: its firmware kind, protocol,
// the options and faults it takes, and every key its firmware's table reads, with range, unit, default
// and the value this file gives.
#include <algorithm>
#include <iomanip>
#include <iostream>

#include "cli/command.hpp"
#include "core/text.hpp"
#include "device/device_spec.hpp"

namespace hilbench {
namespace {

std::string file_value(const nlohmann::json& file, const ConfigKeyDoc& doc) {
  const nlohmann::json* at = &file;
  if (!doc.section.empty()) {
    const auto s = file.find(doc.section);
    if (s == file.end() || !s->is_object()) return "";
    at = &*s;
  }
  const auto v = at->find(doc.key);
  if (v == at->end()) return "";
  return v->is_string() ? v->get<std::string>() : v->dump();
}

void show_device(const std::string& name) {
  const DeviceSpec spec = load_device_file(name);
  std::cout << spec.device << " (" << spec.device_file.string() << ")\n";
  if (!spec.description.empty()) std::cout << spec.description << "\n";
  std::cout << "firmware: " << spec.firmware->name << " - " << spec.firmware->summary << "\n";
  std::cout << "protocol: " << spec.protocol.name << " (" << spec.protocol.file.string() << ", " << spec.protocol.baud << " baud)\n";
  const std::vector<DeviceOption> options = spec.options();
  std::cout << "options: "
            << (options.empty() ? std::string("none beyond the universal ones")
                                : join(options, [](DeviceOption o) { return std::string(device_option_info(o).flag); }))
            << "\n";
  std::cout << "faults: " << join(spec.faults(), [](Fault f) { return fault_kind(f).name; }) << "\n";
  std::vector<ConfigKeyDoc> docs = engine_key_docs();
  for (auto& d : spec.firmware->config_docs()) docs.push_back(std::move(d));
  std::size_t width = 0;
  for (const auto& d : docs) width = std::max(width, d.section.size() + d.key.size() + 1);
  std::cout << "keys (the engine's uart, then " << spec.firmware->name << "'s table; value: this file's, or the default):\n";
  for (const auto& d : docs) {
    const std::string key = d.section.empty() ? d.key : d.section + "." + d.key;
    const std::string given = file_value(spec.device_json, d);
    const std::string value = given.empty() ? (d.fallback.empty() ? "-" : d.fallback + " (default)") : given;
    std::cout << "  " << std::left << std::setw(static_cast<int>(width + 2)) << key << std::setw(22) << value << std::setw(6) << d.unit
              << (d.range.empty() ? "" : d.range + " ") << d.meaning << "\n";
  }
}

int run_devices(const cli::ParsedOptions& options) {
  if (options.has("show")) {
    show_device(options.get("show"));
    return 0;
  }
  const auto devices = list_devices();
  std::size_t name_width = 0, firmware_width = 0, protocol_width = 0;
  for (const auto& d : devices) {
    name_width = std::max(name_width, d.name.size());
    firmware_width = std::max(firmware_width, d.firmware.size());
    protocol_width = std::max(protocol_width, d.protocol.size());
  }
  for (const auto& d : devices) {
    std::cout << std::left << std::setw(static_cast<int>(name_width + 2)) << d.name << std::setw(static_cast<int>(firmware_width + 2))
              << d.firmware << std::setw(static_cast<int>(protocol_width + 2)) << d.protocol << d.description << "\n";
  }
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "devices",
    .summary = "list device files (fixtures/devices): firmware kind, protocol, description",
    .description = "Each line: device name, firmware kind, protocol, description. --show prints the options and\n"
                   "faults the device takes and every key of its file, with unit, range, default and the file's value.",
    .options = {{"show", "NAME", "show one device (a name in fixtures/devices or a device file)", ""}},
    .run = run_devices,
});

}  // namespace
}  // namespace hilbench
