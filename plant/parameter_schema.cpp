#include "parameter_schema.hpp"

#include <cmath>
#include <sstream>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"

namespace hilbench {

namespace {
constexpr std::size_t npos = static_cast<std::size_t>(-1);

}  // namespace

std::string describe_range(const ParameterSpec& spec) {
  const bool has_min = std::isfinite(spec.min);
  const bool has_max = std::isfinite(spec.max);
  if (has_min && has_max) return "in [" + format_number(spec.min) + ", " + format_number(spec.max) + "]";
  if (has_min) return spec.min == 0.0 ? "a number >= 0" : ">= " + format_number(spec.min);
  if (has_max) return "<= " + format_number(spec.max);
  return "a finite number";
}

ParameterSet::ParameterSet(std::span<const ParameterSpec> schema)
    : schema_(schema), values_(schema.size(), std::numeric_limits<double>::quiet_NaN()) {
  for (std::size_t i = 0; i < schema_.size(); ++i) values_[i] = schema_[i].when_absent;
}

std::size_t ParameterSet::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < schema_.size(); ++i) {
    if (schema_[i].name == name) return i;
  }
  return npos;
}

double ParameterSet::get(const std::string& name) const {
  const std::size_t i = index_of(name);
  if (i == npos) throw ConfigError("unknown parameter '" + name + "'");
  return values_[i];
}

void ParameterSet::set(const std::string& name, double value) {
  const std::size_t i = index_of(name);
  if (i == npos) throw ConfigError("unknown parameter '" + name + "'");
  const ParameterSpec& spec = schema_[i];
  if (!std::isfinite(value) || value < spec.min || value > spec.max) {
    throw ConfigError(name + ": expected " + describe_range(spec) + " (" + spec.unit + "), got " +
                      format_number(value));
  }
  values_[i] = value;
}

nlohmann::json ParameterSet::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < schema_.size(); ++i) out[schema_[i].name] = values_[i];
  return out;
}

void ParameterSet::apply_json(const nlohmann::json& object, const std::string& where, bool require_all) {
  if (!object.is_object()) {
    throw ConfigError(where + ": expected an object of parameters, got " + json_type_name(object));
  }
  for (const auto& [key, value] : object.items()) {
    const std::size_t i = index_of(key);
    if (i == npos) {
      const std::string known = join(schema_, [](const auto& spec) { return spec.name; });
      throw ConfigError(where + "." + key + ": unknown parameter (known: " + known + ")");
    }
    if (!value.is_number()) {
      throw ConfigError(where + "." + key + ": expected a number (" + schema_[i].unit + "), got " +
                        json_type_name(value));
    }
    try {
      set(key, value.get<double>());
    } catch (const ConfigError& e) {
      throw ConfigError(where + "." + e.what());
    }
  }
  if (require_all) {
    for (const auto& spec : schema_) {
      if (!object.contains(spec.name) && std::isfinite(spec.when_absent)) {
        values_[index_of(spec.name)] = spec.when_absent;
      } else if (!object.contains(spec.name)) {
        throw ConfigError(where + "." + spec.name + ": missing key (expected " + describe_range(spec) +
                          ", " + spec.unit + ": " + spec.meaning + ")");
      }
    }
  }
}

}  // namespace hilbench
