// hilbench plants: list presets, or show one preset's parameters with units and meaning.
#include <algorithm>
#include <iomanip>
#include <iostream>

#include "cli/command.hpp"
#include "plant/plant_definition.hpp"
#include "plant/plant_registry.hpp"

namespace hilbench {
namespace {

int run_plants(const cli::ParsedOptions& options) {
  if (options.has("show")) {
    const PlantDefinition plant = load_plant(options.get("show"));
    const auto& params = plant.model->parameters();
    std::cout << plant.name << " (model " << plant.model->model_name() << ", " << plant.file.string() << ")\n";
    if (!plant.description.empty()) std::cout << plant.description << "\n";
    const auto list = [](const char* title, std::span<const SignalSpec> specs) {
      std::cout << title << ":";
      for (const auto& s : specs) std::cout << " " << s.name << " [" << s.unit << "]";
      std::cout << "\n";
    };
    list("states", plant.model->state_specs());
    list("inputs", plant.model->input_specs());
    list("disturbances", plant.model->disturbance_specs());
    list("outputs", plant.model->output_specs());
    std::cout << "parameters:\n";
    for (std::size_t i = 0; i < params.size(); ++i) {
      const auto& spec = params.schema()[i];
      std::cout << "  " << std::left << std::setw(24) << spec.name << std::setw(12) << params[i] << std::setw(16)
                << spec.unit << spec.meaning << "\n";
    }
    return 0;
  }
  // Columns as wide as their longest entry, so a long preset name never runs into its model's.
  const auto presets = list_presets();
  std::size_t name_width = 0, model_width = 0;
  for (const auto& preset : presets) {
    name_width = std::max(name_width, preset.name.size());
    model_width = std::max(model_width, preset.model.size());
  }
  for (const auto& preset : presets) {
    std::cout << std::left << std::setw(static_cast<int>(name_width + 2)) << preset.name << std::setw(static_cast<int>(model_width + 2))
              << preset.model << preset.description << "\n";
  }
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "plants",
    .summary = "list plant presets (fixtures/plants), one per line",
    .description = "Each line: preset name, model, description. --show prints a preset's states, inputs and\n"
                   "parameters with units and meaning.",
    .options = {{"show", "NAME", "show one preset (or plant file) in full", ""}},
    .run = run_plants,
});

}  // namespace
}  // namespace hilbench
