#pragma once
// What a loaded device is then used for, so a file that loads but cannot run is found too: built as serve
// builds it, booted, sent ten commands of zeros 10 ms apart (a device without commands runs as long on its
// own), with its descriptions and state serialized as serve prints them and the control channel sends them.
#include <limits>
#include <vector>

#include "device/device.hpp"

namespace hilbench::fuzz {

inline void exercise_device(DeviceSpec spec) {
  DeviceOptions options;
  options.boot_ms = 0;
  const auto device = build_device(std::move(spec), options);
  McuEngine& engine = device->engine();
  engine.power_on(0);
  engine.run_until(1'000'000);
  const std::vector<std::uint8_t> command(device->protocol().command.size(), 0);
  for (BenchNs k = 1; k <= 10; ++k) {
    const BenchNs t = k * 10'000'000;
    if (!command.empty()) engine.receive(command, t, t);
    engine.run_until(t + 1'000'000);
    (void)engine.take_scheduled();
  }
  (void)device->describe().dump();
  (void)device->settings_text();
  (void)engine.firmware().state_json().dump();
  (void)device->plant().model().parameters().to_json().dump();
}

}  // namespace hilbench::fuzz
