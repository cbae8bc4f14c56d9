#pragma once
// A device, built: its plant (simulator), its firmware inside the MCU engine, its faults, and (when asked)
// its packet record. build_device() is the one place that assembles them, for `serve`, the scenario runner,
// the in-process device of `hilbench firmware`, the tests and benchmarks alike.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "device_options.hpp"
#include "device_spec.hpp"
#include "faults/fault_set.hpp"
#include "mcu/mcu_engine.hpp"
#include "mcu/packet_recorder.hpp"
#include "plant/plant_simulator.hpp"

namespace hilbench {

// The clocks of a record's time columns: wall columns count from wall_epoch_ns (CLOCK_MONOTONIC), model
// columns from model_epoch_ns (the same epoch in real clock; 0, simulated seconds, in lockstep).
struct RecordTimebase {
  std::int64_t wall_epoch_ns = 0;
  std::int64_t model_epoch_ns = 0;
};

class Device {
 public:
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device();

  [[nodiscard]] PlantSimulator& plant() { return *plant_; }
  [[nodiscard]] const PlantSimulator& plant() const { return *plant_; }
  [[nodiscard]] McuEngine& engine() { return *engine_; }
  [[nodiscard]] const McuEngine& engine() const { return *engine_; }
  [[nodiscard]] FaultSet& faults() { return faults_; }
  [[nodiscard]] const FaultSet& faults() const { return faults_; }
  [[nodiscard]] PacketRecorder* recorder() { return recorder_.get(); }
  [[nodiscard]] const DeviceSpec& spec() const { return spec_; }
  [[nodiscard]] const ProtocolSpec& protocol() const { return spec_.protocol; }
  [[nodiscard]] const std::string& plant_name() const { return spec_.plant.name; }

  // The settings in effect, each with its source: the line speed, the loop's poll delay, the firmware's.
  [[nodiscard]] std::vector<EffectiveSetting> settings() const;
  // "i2c_read_us=546.3 (fixtures/devices/aeroshield.json), ...": the settings line serve prints after its ready line.
  [[nodiscard]] std::string settings_text() const;
  // What the dashboard draws and offers: the device's name, firmware and drawing (from its device file).
  [[nodiscard]] nlohmann::json describe() const;

 private:
  friend std::unique_ptr<Device> build_device(DeviceSpec spec, const DeviceOptions& options, const std::filesystem::path& record,
                                              RecordTimebase timebase);
  Device(DeviceSpec spec, FaultSet faults);

  DeviceSpec spec_;  // its plant model has moved into plant_
  FaultSet faults_;
  std::unique_ptr<PlantSimulator> plant_;
  std::unique_ptr<McuEngine> engine_;
  std::unique_ptr<PacketRecorder> recorder_;
  std::vector<EffectiveSetting> engine_settings_;
};

// Refuses every option the device does not take (naming the device, the option and what it does take),
// applies the integrator override, and builds. `record`: a packet record file; empty: none.
[[nodiscard]] std::unique_ptr<Device> build_device(DeviceSpec spec, const DeviceOptions& options, const std::filesystem::path& record = {},
                                                   RecordTimebase timebase = {});

}  // namespace hilbench
