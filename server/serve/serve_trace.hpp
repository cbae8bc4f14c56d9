#pragma once
// `hilbench serve --vcd FILE [--vcd-signals uart,i2c,plant]`: the emulated device's UART lines, its
// modelled I²C read window and the plant in one VCD on bench time (simulated seconds in lockstep, the
// bench clock in real time). Kept out of ServeSession: the session makes one and holds it.
#include <memory>

#include <nlohmann/json.hpp>

#include "device/device.hpp"
#include "serve_options.hpp"
#include "trace/modelled_device_trace.hpp"
#include "trace/vcd_writer.hpp"

namespace hilbench {

class ServeTrace {
 public:
  ServeTrace(const ServeOptions& options, Device& device);
  ~ServeTrace();  // detaches from the engine, then writes the rest of the file
  ServeTrace(const ServeTrace&) = delete;
  ServeTrace& operator=(const ServeTrace&) = delete;
  void add_stats(nlohmann::json& j) const;

 private:
  McuEngine& engine_;
  VcdWriter vcd_;
  ModelledDeviceTrace device_;
};

// Null without --vcd. ConfigError for an unwritable file or a bad --vcd-signals list.
std::unique_ptr<ServeTrace> make_serve_trace(const ServeOptions& options, Device& device);

}  // namespace hilbench
