#pragma once
// Declared parameters of a plant model: name, unit, admissible range and meaning. A model declares its
// schema once; loading, validation, listing and live changes all go through it, so a new model never
// re-implements checks.
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hilbench {

struct ParameterSpec {
  std::string name;
  std::string unit;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::string meaning;
  // Whether `hilbench identify` fits it by default: the parameters a recorded input/output experiment
  // determines (friction, gains, time constants), not geometry the data cannot separate or constants of
  // the rig's build (stopper angles, encoder resolution, supply limits).
  bool identifiable = false;
  // The value a plant file that omits the key gets: NaN (the key is required) except for the terms of a
  // model structure that is off by default (a thrust nonlinearity, say), whose value here switches the term
  // off. Presets written before the term existed keep loading, bit for bit the same plant.
  double when_absent = std::numeric_limits<double>::quiet_NaN();
};

// Parameter values by index in the schema order (the model reads them by index, fast) and by name.
class ParameterSet {
 public:
  ParameterSet() = default;
  explicit ParameterSet(std::span<const ParameterSpec> schema);

  [[nodiscard]] double operator[](std::size_t index) const { return values_[index]; }
  [[nodiscard]] double get(const std::string& name) const;
  void set(const std::string& name, double value);  // validated against the spec; throws ConfigError
  [[nodiscard]] std::size_t size() const { return values_.size(); }
  [[nodiscard]] std::span<const ParameterSpec> schema() const { return schema_; }
  [[nodiscard]] nlohmann::json to_json() const;

  // Applies every key of `object`. `where` prefixes messages ("plants/x.json: params").
  // With require_all, each schema key must be present (a complete plant file) unless its spec gives a
  // value when_absent; otherwise a partial override. Unknown keys, wrong types and out-of-range values are errors.
  void apply_json(const nlohmann::json& object, const std::string& where, bool require_all);

 private:
  [[nodiscard]] std::size_t index_of(const std::string& name) const;  // npos if unknown
  std::span<const ParameterSpec> schema_;
  std::vector<double> values_;
};

[[nodiscard]] std::string describe_range(const ParameterSpec& spec);

}  // namespace hilbench
