#pragma once
#include <string>

namespace hilbench {

// A setting's value in effect and where it came from, so a user can see that their flag or file was
// honoured (the ready line, the control channel's state).
struct EffectiveSetting {
  std::string name;    // "i2c_read_us"
  std::string value;   // "546.3", "uniform:0:8", "saturate"
  std::string source;  // the flag ("--i2c-us"), the file ("fixtures/devices/aeroshield.json"), or "built-in"
};

}  // namespace hilbench
