#include "host_controller.hpp"

#include <algorithm>
#include <cmath>

#include "plant/config_error.hpp"

namespace hilbench::scenario {

ControllerRegistry& ControllerRegistry::instance() {
  static ControllerRegistry registry;
  return registry;
}

bool ControllerRegistry::add(RegisteredController c) {
  controllers_.push_back(std::move(c));
  std::sort(controllers_.begin(), controllers_.end(), [](const auto& a, const auto& b) { return a.type < b.type; });
  return true;
}

const RegisteredController* ControllerRegistry::find(const std::string& type) const {
  for (const auto& c : controllers_) {
    if (c.type == type) return &c;
  }
  return nullptr;
}

std::string ControllerRegistry::known() const {
  std::string out = "command, listen";  // the runner's own host kinds, then the registered controllers
  for (const auto& c : controllers_) out += ", " + c.type;
  return out;
}

double section_number(const nlohmann::json& s, const std::string& key, double fallback, const std::string& where) {
  if (!s.contains(key)) return fallback;
  const auto& v = s.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw ConfigError(where + "." + key + ": expected a finite number");
  return v.get<double>();
}

std::vector<double> section_numbers(const nlohmann::json& s, const std::string& key, std::size_t count, const std::string& where) {
  if (!s.contains(key)) throw ConfigError(where + "." + key + ": missing key");
  const auto& v = s.at(key);
  if (!v.is_array() || v.size() != count) {
    throw ConfigError(where + "." + key + ": expected an array of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    if (!v[i].is_number()) throw ConfigError(where + "." + key + "[" + std::to_string(i) + "]: expected a number");
    out.push_back(v[i].get<double>());
  }
  return out;
}

std::vector<std::string> section_names(const nlohmann::json& s, const std::string& key, const std::string& where) {
  if (!s.contains(key)) throw ConfigError(where + "." + key + ": missing key");
  const auto& v = s.at(key);
  if (!v.is_array() || v.empty()) throw ConfigError(where + "." + key + ": expected an array of measurement names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) throw ConfigError(where + "." + key + "[" + std::to_string(i) + "]: expected a name");
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

}  // namespace hilbench::scenario
