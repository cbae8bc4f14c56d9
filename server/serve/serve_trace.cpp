#include "serve_trace.hpp"

#include "core/config_error.hpp"

namespace hilbench {

namespace {
TraceSignals serve_signals(const std::string& list) {
  return TraceSignals(list, {"uart", "i2c", "plant"},
                      {{"twi", "serve models the I2C read as a window (group i2c), it has no SDA/SCL pins; `hilbench firmware --role device` has"},
                       {"pwm", "serve has no AVR pins; the motor input is in group plant"},
                       {"adc", "serve has no AVR pins"}});
}
}  // namespace

ServeTrace::ServeTrace(const ServeOptions& options, Device& device)
    : engine_(device.engine()), vcd_(options.vcd, "--vcd"), device_(vcd_, "device", serve_signals(options.vcd_signals), device.plant()) {
  engine_.set_trace(&device_);
}

ServeTrace::~ServeTrace() { engine_.set_trace(nullptr); }

void ServeTrace::add_stats(nlohmann::json& j) const {
  j["vcd_changes"] = vcd_.changes();
  j["vcd_late_changes"] = vcd_.late();
}

std::unique_ptr<ServeTrace> make_serve_trace(const ServeOptions& options, Device& device) {
  if (options.vcd.empty()) {
    if (!options.vcd_signals.empty()) throw ConfigError("--vcd-signals: needs --vcd FILE");
    return nullptr;
  }
  return std::make_unique<ServeTrace>(options, device);
}

}  // namespace hilbench
