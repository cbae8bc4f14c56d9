#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace hilbench {

enum class IntegratorMethod { cvode, rk4, arkode };

// A plant file's "integrator" object. It holds the settings of every backend, so that switching the method
// (`--integrator`, a scenario override) uses the settings tuned for that backend on this plant; "method"
// picks the one that runs. `hilbench bench-integrators --all` measures all three on every preset
// (docs/performance.md#integrator-benchmark-hilbench-bench-integrators).
struct IntegratorSettings {
  IntegratorMethod method = IntegratorMethod::cvode;
  double rtol = 1e-7;        // CVODE relative tolerance
  double atol = 1e-9;        // CVODE absolute tolerance (all states)
  double max_step_s = 0.01;  // CVODE largest internal step; bounds how far a guard can be overshot
  double rk4_step_s = 1e-3;  // fixed step of the RK4 backend

  // ARKODE ERKStep: explicit adaptive Runge–Kutta with an embedded error estimate and root finding; a
  // restart keeps the step size the controller had reached (ArkodeIntegrator::restart). Its own
  // tolerances, because its error estimate is not CVODE's. Same weighted RMS norm as CVODE:
  // |e_i| / (arkode_rtol |x_i| + arkode_atol) for every state. The presets' values (for all three methods)
  // are the fastest of `bench-integrators --sweep` that keep every angle within 1e-5 rad of the reference
  // on every run.
  double arkode_rtol = 1e-7;
  double arkode_atol = 1e-9;
  // Largest internal step. A guard is only checked at the end of each step, so a guard that crosses zero
  // and back within one step (a joint's speed just touching zero: a grazing stick-slip event) is missed,
  // as by RK4 at the same step; whether it is depends on where the steps fall more than on their length
  // (furuta-seed000, seed 20: RK4 misses one at 2.5 and 1.25 ms, not at 2 or 1 ms). This bounds it, as
  // max_step_s does for CVODE: on furuta-seed000 at 2.5 ms, seed 11 misses one and ends 1.2e-5 rad off,
  // so its preset takes 1.25 ms. Steps also end at every advance_to() instant (a stop time), so a sample
  // period shorter than this bounds them too.
  double arkode_max_step_s = 0.01;
  // The Butcher table, by its SUNDIALS name (ARKODE_*, arkode_butcher_erk.h). Cash–Karp 5(4) by default:
  // in the sweep it is the fastest accurate table on all eight presets; the fastest accurate
  // Dormand–Prince 5(4) setting takes 4-25 % longer, Bogacki–Shampine 3(2) 1.5-12x as long. Not
  // ARKODE_VERNER_8_5_6: in SUNDIALS 6.4 it misses its tolerance by far on these plants (2.5e-6 rad at
  // rtol 1e-8 on the AeroShield record, where Dormand–Prince reaches 1e-8).
  std::string arkode_table = "ARKODE_CASH_KARP_6_4_5";
};

// Parses the optional "integrator" object of a plant file; `where` names it in errors.
[[nodiscard]] IntegratorSettings parse_integrator_settings(const nlohmann::json& object, const std::string& where);
[[nodiscard]] IntegratorMethod parse_integrator_method(const std::string& text, const std::string& where);
[[nodiscard]] nlohmann::json to_json(const IntegratorSettings& settings);
// "cvode", "arkode" or "rk4": the spelling of a plant file's "method" and of --integrator.
[[nodiscard]] const char* integrator_method_name(IntegratorMethod method);
// One line naming the method and the settings it uses, e.g. "ARKODE ERK DORMAND_PRINCE_7_4_5 rtol 1e-08 ...".
[[nodiscard]] std::string describe(const IntegratorSettings& settings);

}  // namespace hilbench
