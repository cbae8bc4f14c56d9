#include "pwm_pin_trace.hpp"

namespace hilbench {

PwmPinTrace::PwmPinTrace(VcdWriter& vcd, const std::string& scope, const std::string& pin)
    : vcd_(vcd), pin_(vcd.add_wire(scope, pin, 1)), duty_id_(vcd.add_wire(scope, pin + "_duty", 8)) {}

void PwmPinTrace::extend(std::int64_t t) {
  if (t <= drawn_until_) return;
  if (duty_ == 0 || duty_ == 255 || period_ns_ <= 0) {
    vcd_.set(pin_, drawn_until_, duty_ == 255 ? 1 : 0);
    drawn_until_ = t;
    return;
  }
  const std::int64_t high = period_ns_ * duty_ / 255;
  // Edges of every period that begins before t, from the first period not yet drawn.
  std::int64_t k = drawn_until_ / period_ns_;
  for (std::int64_t begin = k * period_ns_; begin < t; begin = (++k) * period_ns_) {
    if (begin >= drawn_until_) vcd_.set(pin_, begin, 1);
    if (begin + high >= drawn_until_ && begin + high < t) vcd_.set(pin_, begin + high, 0);
  }
  drawn_until_ = t;
}

void PwmPinTrace::change(std::int64_t t, std::uint8_t duty, std::int64_t period_ns) {
  extend(t);
  duty_ = duty;
  period_ns_ = period_ns;
  vcd_.set(duty_id_, t, duty);
  // The new level at once: a duty of 0 or 255 is a plain low or high; otherwise the period in progress.
  if (duty == 0 || duty == 255 || period_ns <= 0) {
    vcd_.set(pin_, t, duty == 255 ? 1 : 0);
  } else {
    const std::int64_t phase = t % period_ns;
    vcd_.set(pin_, t, phase < period_ns * duty / 255 ? 1 : 0);
    if (phase < period_ns * duty / 255) vcd_.set(pin_, t - phase + period_ns * duty / 255, 0);
  }
  drawn_until_ = t + 1;
}

}  // namespace hilbench
