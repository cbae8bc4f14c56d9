#include "plant_definition.hpp"

#include <algorithm>

#include "core/config_error.hpp"
#include "core/fixtures_path.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "plant_registry.hpp"

namespace hilbench {

namespace fs = std::filesystem;

PlantDefinition load_plant_file(const fs::path& file, std::string name) {
  const nlohmann::json root = read_json_file(file);
  const std::string where = file.string() + ":";
  if (!root.is_object()) throw ConfigError(where + " expected a JSON object at the top level");
  if (root.contains("protocol")) {
    throw ConfigError(key_path(where, "protocol") + ": a plant file names its device now: \"device\": NAME (fixtures/devices/NAME.json "
                      "holds the protocol and the firmware settings)");
  }
  // "base" and "identified": what `hilbench identify --out` records of a preset's origin (not read here).
  reject_unknown_keys(root, {"model", "description", "device", "params", "integrator", "base", "identified"}, where);

  PlantDefinition def;
  def.name = std::move(name);
  def.file = file;
  const std::string model_name = require_string(root, "model", where);
  const RegisteredModel* registered = PlantModelRegistry::instance().find(model_name);
  if (registered == nullptr) {
    throw ConfigError(key_path(where, "model") + ": unknown model \"" + model_name + "\" (known: " + PlantModelRegistry::instance().known() + ")");
  }
  if (root.contains("description")) def.description = require_string(root, "description", where);
  def.device = root.contains("device") ? require_string(root, "device", where) : model_name;
  def.model = registered->create();
  def.model->parameters().apply_json(require_key(root, "params", where), key_path(where, "params"), true);
  def.model->parameters_changed();
  if (root.contains("integrator")) def.integrator = parse_integrator_settings(root.at("integrator"), key_path(where, "integrator"));
  return def;
}

PlantDefinition load_plant(const std::string& name_or_path) {
  const FixtureFile found = locate_fixture("plant", "plants", name_or_path);
  return load_plant_file(found.file, found.name);
}

std::vector<PresetSummary> list_presets() {
  std::vector<PresetSummary> out;
  const fs::path dir = fixtures_dir() / "plants";
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    PresetSummary summary{entry.path().stem().string(), "?", ""};
    try {
      const nlohmann::json root = read_json_file(entry.path());
      summary.model = root.value("model", "?");
      summary.description = root.value("description", "");
    } catch (const ConfigError& e) {
      summary.description = std::string("(unreadable: ") + e.what() + ")";
    }
    out.push_back(std::move(summary));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

}  // namespace hilbench
