#pragma once
// A plant file (fixtures/plants/NAME.json) names a registered model, gives every one of its parameters,
// names the device it is served as, and optionally the integrator settings:
//   { "model": "aeroshield", "description": "...", "device": "aeroshield", "params": {...}, "integrator": {...} }
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "integrator_settings.hpp"
#include "plant_model.hpp"

namespace hilbench {

struct PlantDefinition {
  std::string name;          // preset name, or the file stem for a path
  std::filesystem::path file;
  std::string description;
  std::string device;        // the device it is served as (fixtures/devices/NAME.json: protocol and firmware)
  std::unique_ptr<PlantModel> model;
  IntegratorSettings integrator;
};

// `name_or_path`: a preset name (fixtures/plants/NAME.json) or a path to a plant JSON file.
[[nodiscard]] PlantDefinition load_plant(const std::string& name_or_path);
[[nodiscard]] PlantDefinition load_plant_file(const std::filesystem::path& file, std::string name);

struct PresetSummary {
  std::string name;
  std::string model;
  std::string description;
};
[[nodiscard]] std::vector<PresetSummary> list_presets();

}  // namespace hilbench
