#include "pwm_conversion.hpp"

#include <cmath>

#include "core/config_error.hpp"

namespace hilbench {

PwmMode parse_pwm_mode(const std::string& text, const std::string& where) {
  if (text == "saturate") return PwmMode::saturate;
  if (text == "avr") return PwmMode::avr;
  throw ConfigError(where + ": expected saturate or avr, got '" + text + "'");
}

std::uint8_t percent_to_pwm(float percent, PwmMode mode) {
  if (mode == PwmMode::saturate) {
    if (!std::isfinite(percent)) return 0;  // the firmware leaves this undefined; the safe answer is off
    const float u = percent < 0.0f ? 0.0f : (percent > 100.0f ? 100.0f : percent);
    return static_cast<std::uint8_t>(u * 2.55f);
  }
  // The product is computed in single precision on the AVR.
  const float scaled = percent * 2.55f;
  if (!std::isfinite(scaled)) return 0;
  // __fixunssfsi: values in (-1, 2^32) convert by truncation toward zero; negative values go through
  // the signed conversion (two's complement), and magnitudes beyond 32 bits give 0 (measured: 1e10 → 0).
  const float truncated = std::trunc(scaled);
  if (truncated >= 4294967296.0f || truncated <= -2147483648.0f) return 0;
  if (truncated < 0.0f) return static_cast<std::uint8_t>(static_cast<std::uint32_t>(static_cast<std::int32_t>(truncated)));
  return static_cast<std::uint8_t>(static_cast<std::uint32_t>(truncated) & 0xFFu);
}

}  // namespace hilbench
