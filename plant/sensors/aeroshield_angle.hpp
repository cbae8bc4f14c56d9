#pragma once
// The AeroShield support library's use of the AS5600 (docs/reference/aeroshield-mcu.md section 4), shared by the MCU
// emulation and any firmware model so both calibrate and convert exactly alike.
//
// At boot, with the pendulum hanging at rest, the library reads RAW ANGLE and programs the output range
// from `below_deg` under to `above_deg` over that resting angle: each offset is rounded to whole raw steps
// (round(|deg| · 4096/360): 60° → 683, 210° → 2389), ZPOS = raw − below and MPOS = raw + above, both
// mod 4096, written as two 2-byte register writes (ZPOS, then MPOS). The range is then 683 + 2389 = 3072 raw
// steps = 270°, spread over the 4096 ANGLE codes. The library remembers ANGLE right after programming as
// the zero and converts a reading as (ANGLE − ANGLE_at_boot) · 360 · 3072 / 4096² degrees, i.e.
// 270/4096 ≈ 0.0659° per ANGLE code.
#include <cstdint>

#include "as5600.hpp"

namespace hilbench {

struct As5600RangeCalibration {
  double below_deg = 60.0;   // range start under the resting angle
  double above_deg = 210.0;  // range end over the resting angle
};

// Programs ZPOS and MPOS around the current RAW ANGLE, as the support library does at boot. Like the
// library, the signs of the offsets are ignored (their absolute values are used).
void program_range_around(As5600& sensor, double below_deg, double above_deg);
void program_range_around(As5600& sensor, const As5600RangeCalibration& calibration = {});

// Degrees per ANGLE code for a calibration: 360 · (below_steps + above_steps) / 4096², with the offsets
// rounded to whole raw steps as program_range_around() does. 270/4096 for the default.
[[nodiscard]] double aeroshield_degrees_per_step(const As5600RangeCalibration& calibration = {});

// The pendulum angle the library reports: (angle − angle_at_boot) · 360 · 3072 / 4096² degrees, where
// `angle_at_boot` is the ANGLE read right after the calibration. Negative below the resting angle.
[[nodiscard]] double aeroshield_degrees(std::uint16_t angle, std::uint16_t angle_at_boot);
[[nodiscard]] double aeroshield_degrees(std::uint16_t angle, std::uint16_t angle_at_boot,
                                        const As5600RangeCalibration& calibration);

}  // namespace hilbench
