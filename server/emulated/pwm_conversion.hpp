#pragma once
// Percent command → 8-bit PWM duty, two ways (docs/reference/aeroshield-mcu.md section 3):
//  saturate: the seed's text (eqs. 1-3): clamp to [0, 100] %, then byte(u · 2.55); NaN/Inf → 0.
//  avr:      the published sketch: no clamp; AVR float → unsigned long (avr-libc __fixunssfsi) keeps the
//            low byte, so 101 % gives PWM 1. Reproduces the table measured in simavr.
#include <cstdint>
#include <string>

namespace hilbench {

enum class PwmMode { saturate, avr };

// "saturate" or "avr"; ConfigError "WHERE: expected saturate or avr, got ..." otherwise.
[[nodiscard]] PwmMode parse_pwm_mode(const std::string& text, const std::string& where);
[[nodiscard]] std::uint8_t percent_to_pwm(float percent, PwmMode mode);

}  // namespace hilbench
