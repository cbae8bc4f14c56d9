#pragma once
// A PWM output in a VCD: the duty (0..255, what analogWrite() asked for) and the pin itself, drawn as
// the timer would drive it: high for duty/255 of each period, periods counted from simulated time 0
// (the timer free-runs from reset). The waveform of a held duty is written up to the present at each
// extend(), so it stays within the writer's reordering margin however long the duty is held.
#include <cstdint>
#include <string>

#include "trace/vcd_writer.hpp"

namespace hilbench {

class PwmPinTrace {
 public:
  PwmPinTrace(VcdWriter& vcd, const std::string& scope, const std::string& pin);
  // From t on the pin runs at `duty` with this period (0: the timer is stopped, the pin holds its level).
  void change(std::int64_t t_ns, std::uint8_t duty, std::int64_t period_ns);
  void extend(std::int64_t t_ns);  // draws the waveform up to t_ns

 private:
  VcdWriter& vcd_;
  VcdWriter::Id pin_, duty_id_;
  std::uint8_t duty_ = 0;
  std::int64_t period_ns_ = 0;
  std::int64_t drawn_until_ = 0;
};

}  // namespace hilbench
