#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace hilbench {

enum class IntegratorMethod { cvode, rk4 };

struct IntegratorSettings {
  IntegratorMethod method = IntegratorMethod::cvode;
  double rtol = 1e-7;        // CVODE relative tolerance
  double atol = 1e-9;        // CVODE absolute tolerance (all states)
  double max_step_s = 0.01;  // CVODE largest internal step; bounds how far a guard can be overshot
  double rk4_step_s = 1e-3;  // fixed step of the RK4 backend
};

// Parses the optional "integrator" object of a plant file; `where` names it in errors.
[[nodiscard]] IntegratorSettings parse_integrator_settings(const nlohmann::json& object, const std::string& where);
[[nodiscard]] IntegratorMethod parse_integrator_method(const std::string& text, const std::string& where);
[[nodiscard]] nlohmann::json to_json(const IntegratorSettings& settings);

}  // namespace hilbench
