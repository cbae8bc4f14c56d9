#pragma once
// A geared DC motor driven by an H-bridge from an MCU's PWM output, in the form of seed 004
// (docs/reference/seed_004.md §1.7, §2.2, §3.6, §4.2; the Quanser SRV02 form):
//
//   v_cmd ── clamp ±V_supply ── PWM counts = round(v/V_supply · full_scale) ── dead zone |counts| < dz → 0
//         ── |counts| + direction bit to the H-bridge ── V_m = direction · |counts|/full_scale · V_supply
//   τ = η_m η_g k_t k_g (V_m − k_g k_m θ̇) / R_m = G1·V_m − G2·θ̇
//
// Where the dead zone sits, and why: the report states it in PWM counts ("PWM signals within the range
// of (−40, 40) do not result in actuation"), on the signal its controller outputs to its "PWM and
// Direction" block. So it acts on the integer duty after saturation and quantisation, before the
// direction split — it is what the motor does with a small duty (stiction, bridge turn-on), not something
// the host computes. It is a threshold: a duty at or beyond it is applied in full (not reduced by 40,
// as a Simulink Dead Zone block would), since the report only says that the inside does nothing.
// Inside the dead zone the bridge drives 0 V (both low sides on, as in the averaged model the report
// linearises), so the winding still brakes through back-EMF; at rest that is no torque at all.
//
// The chain is a pure function of the command and is applied once per command (PlantModel's
// condition_inputs), so the right-hand side stays smooth in V_m and linearisation sees the ideal actuator
// the report's linear model has (its Scenario 1, "ideal motor, no dead-zone").
#include <algorithm>
#include <cmath>

namespace hilbench {

struct GearedMotor {
  double torque_constant = 0.0;    // k_t, N m/A
  double back_emf_constant = 0.0;  // k_m, V s/rad
  double resistance = 1.0;         // R_m, ohm (armature inductance neglected: current is algebraic)
  double gear_ratio = 1.0;         // k_g
  double motor_efficiency = 1.0;   // η_m
  double gearbox_efficiency = 1.0; // η_g
  // k_t and k_m already referred to the output shaft (identified from output-shaft RPM): the gear ratio
  // then must not multiply them again (docs/reference/seed_004.md §1.9 "Alternative linear models").
  bool constants_at_output_shaft = false;

  [[nodiscard]] double effective_ratio() const { return constants_at_output_shaft ? 1.0 : gear_ratio; }
  // Output-shaft torque per armature volt, and per rad/s of output-shaft speed (back-EMF drag).
  [[nodiscard]] double g1() const {
    return motor_efficiency * gearbox_efficiency * torque_constant * effective_ratio() / resistance;
  }
  [[nodiscard]] double g2() const { return g1() * effective_ratio() * back_emf_constant; }

  template <class S>
  [[nodiscard]] S torque(double armature_volts, const S& output_speed) const {
    return g1() * armature_volts - g2() * output_speed;
  }
};

struct PwmBridge {
  double supply_voltage = 12.0;     // V; the battery, so also the largest |V_m|
  double full_scale_counts = 255.0; // duty counts that mean 100 % (8-bit analogWrite assumed)
  double dead_zone_counts = 40.0;   // |counts| below this drive nothing

  // Signed duty counts for a command in volts (a NaN command is treated as 0: nothing driven).
  [[nodiscard]] double counts(double v_cmd) const {
    if (!std::isfinite(v_cmd) || supply_voltage <= 0.0) return 0.0;
    const double v = std::clamp(v_cmd, -supply_voltage, supply_voltage);
    const double c = std::round(v / supply_voltage * full_scale_counts);
    return std::abs(c) < dead_zone_counts ? 0.0 : c;
  }
  // The averaged armature voltage the bridge delivers for those counts.
  [[nodiscard]] double armature_volts(double v_cmd) const {
    return counts(v_cmd) / full_scale_counts * supply_voltage;
  }
  // Recovers the duty counts from a delivered voltage (for reporting what the bridge is doing).
  [[nodiscard]] double counts_of_volts(double volts) const {
    return supply_voltage > 0.0 ? std::round(volts / supply_voltage * full_scale_counts) : 0.0;
  }
};

}  // namespace hilbench
