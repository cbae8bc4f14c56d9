#include "plant_registry.hpp"

#include <algorithm>
#include <stdexcept>

namespace hilbench {

PlantModelRegistry& PlantModelRegistry::instance() {
  static PlantModelRegistry registry;  // constructed on first use: safe from static-init order
  return registry;
}

bool PlantModelRegistry::add(RegisteredModel model) {
  if (find(model.name) != nullptr) throw std::logic_error("plant model registered twice: " + model.name);
  models_.push_back(std::move(model));
  return true;
}

const RegisteredModel* PlantModelRegistry::find(const std::string& name) const {
  const auto it = std::find_if(models_.begin(), models_.end(), [&](const auto& m) { return m.name == name; });
  return it == models_.end() ? nullptr : &*it;
}

std::vector<std::string> PlantModelRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& m : models_) out.push_back(m.name);
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t index_of_signal(std::span<const SignalSpec> specs, const std::string& name) {
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].name == name) return i;
  }
  return static_cast<std::size_t>(-1);
}

}  // namespace hilbench
