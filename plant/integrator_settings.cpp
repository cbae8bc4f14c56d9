#include "integrator_settings.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <string_view>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"

namespace hilbench {

namespace {

// The explicit tables SUNDIALS 6.4 builds in (ARKODE_ERKTableID, arkode_butcher_erk.h), by the name
// ERKStepSetTableName takes. Checked here so that a misspelt table is a configuration error naming the
// choices, not a solver failure at the first step.
constexpr std::array<std::string_view, 15> kErkTables{
    "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
    "ARKODE_ZONNEVELD_5_3_4",      "ARKODE_ARK436L2SA_ERK_6_3_4",   "ARKODE_SAYFY_ABURUB_6_3_4",
    "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",         "ARKODE_DORMAND_PRINCE_7_4_5",
    "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",           "ARKODE_FEHLBERG_13_7_8",
    "ARKODE_KNOTH_WOLKE_3_3",      "ARKODE_ARK437L2SA_ERK_7_3_4",   "ARKODE_ARK548L2SAb_ERK_8_4_5",
};

}  // namespace

const char* integrator_method_name(IntegratorMethod method) {
  switch (method) {
    case IntegratorMethod::cvode: return "cvode";
    case IntegratorMethod::arkode: return "arkode";
    case IntegratorMethod::rk4: return "rk4";
  }
  return "?";
}

IntegratorMethod parse_integrator_method(const std::string& text, const std::string& where) {
  if (text == "cvode") return IntegratorMethod::cvode;
  if (text == "arkode") return IntegratorMethod::arkode;
  if (text == "rk4") return IntegratorMethod::rk4;
  throw ConfigError(where + ": expected \"cvode\", \"arkode\" or \"rk4\", got \"" + text + "\"");
}

IntegratorSettings parse_integrator_settings(const nlohmann::json& object, const std::string& where) {
  IntegratorSettings s;
  if (!object.is_object()) throw ConfigError(where + ": expected an object");
  reject_unknown_keys(object,
                      {"method", "rtol", "atol", "max_step_s", "rk4_step_s", "arkode_rtol", "arkode_atol",
                       "arkode_max_step_s", "arkode_table"},
                      where);
  if (object.contains("method")) s.method = parse_integrator_method(require_string(object, "method", where), where + ".method");
  const auto positive = [&](const char* key, double& field) {
    if (!object.contains(key)) return;
    const double v = require_number(object.at(key), where + "." + key);
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw ConfigError(where + "." + key + ": expected a number > 0, got " + object.at(key).dump());
    }
    field = v;
  };
  // A step (or step limit) below a microsecond is below the MCU's own clock (micros()) and a plant file
  // with one cannot be served: 1e-10 s took a minute of CPU per simulated second, so `serve` fell behind
  // for ever and one fuzzed file hung a harness. A relative tolerance below 1e-14 is under what doubles
  // resolve in these states (the solvers then only shrink their steps).
  const auto at_least = [&](const char* key, double& field, double floor, const char* why) {
    positive(key, field);
    if (object.contains(key) && field < floor) {
      throw ConfigError(where + "." + key + ": expected a number >= " + format_number(floor) + " (" + why + "), got " +
                        object.at(key).dump());
    }
  };
  constexpr double kMinStepS = 1e-6;
  constexpr double kMinRtol = 1e-14;
  at_least("rtol", s.rtol, kMinRtol, "below what doubles resolve");
  positive("atol", s.atol);
  at_least("max_step_s", s.max_step_s, kMinStepS, "1 us, the MCU's clock resolution");
  at_least("rk4_step_s", s.rk4_step_s, kMinStepS, "1 us, the MCU's clock resolution");
  at_least("arkode_rtol", s.arkode_rtol, kMinRtol, "below what doubles resolve");
  positive("arkode_atol", s.arkode_atol);
  at_least("arkode_max_step_s", s.arkode_max_step_s, kMinStepS, "1 us, the MCU's clock resolution");
  if (object.contains("arkode_table")) {
    const std::string table = require_string(object, "arkode_table", where);
    bool known = false;
    for (const auto name : kErkTables) known = known || name == table;
    if (!known) {
      std::string names;
      for (const auto name : kErkTables) names += (names.empty() ? "" : ", ") + std::string(name);
      throw ConfigError(where + ".arkode_table: unknown explicit Butcher table \"" + table + "\" (one of " + names + ")");
    }
    s.arkode_table = table;
  }
  return s;
}

nlohmann::json to_json(const IntegratorSettings& s) {
  return {{"method", integrator_method_name(s.method)},
          {"rtol", s.rtol},
          {"atol", s.atol},
          {"max_step_s", s.max_step_s},
          {"rk4_step_s", s.rk4_step_s},
          {"arkode_rtol", s.arkode_rtol},
          {"arkode_atol", s.arkode_atol},
          {"arkode_max_step_s", s.arkode_max_step_s},
          {"arkode_table", s.arkode_table}};
}

std::string describe(const IntegratorSettings& s) {
  std::ostringstream out;
  switch (s.method) {
    case IntegratorMethod::cvode:
      out << "CVODE BDF rtol " << s.rtol << " atol " << s.atol << " max step " << s.max_step_s * 1e3 << " ms";
      break;
    case IntegratorMethod::arkode: {
      std::string_view table = s.arkode_table;
      if (table.starts_with("ARKODE_")) table.remove_prefix(7);
      out << "ARKODE ERK " << table << " rtol " << s.arkode_rtol << " atol " << s.arkode_atol << " max step "
          << s.arkode_max_step_s * 1e3 << " ms";
      break;
    }
    case IntegratorMethod::rk4: out << "RK4 fixed step " << s.rk4_step_s * 1e3 << " ms"; break;
  }
  return out.str();
}

}  // namespace hilbench
