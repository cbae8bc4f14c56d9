#pragma once
// The first line of a packet record ("# hilbench record {JSON}", mcu/packet_recorder.hpp): everything a
// rerun needs besides the journal to rebuild the same device. Written by build_device(), read back by
// `hilbench rerun`; both directions live here so they cannot drift apart.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "device_options.hpp"
#include "device_spec.hpp"

namespace hilbench {

// A stable hash (16 hex digits) of what makes a plant behave: its model, every parameter and the
// integrator settings of its file. Two presets differ in it; the same preset on two machines agrees.
[[nodiscard]] std::string plant_hash(const PlantDefinition& plant);
// The same of the device file (the MCU side: firmware settings, UART) and its protocol's name.
[[nodiscard]] std::string device_hash(const DeviceSpec& spec);

// The header's JSON for a device built from `spec` with `options` (the time bases are added by the
// recorder).
[[nodiscard]] nlohmann::json record_header(const DeviceSpec& spec, const DeviceOptions& options);

struct RecordHeader {
  int format = 0;
  std::string hilbench, revision;  // of the bench that recorded
  std::string plant;               // a preset name, or the plant file's path
  std::string plant_hash, device, device_hash, protocol;
  DeviceOptions options;           // lockstep_ts_s > 0: a lockstep run
  std::int64_t wall_epoch_ns = 0, model_epoch_ns = 0;
};

// Parses the header line's JSON; ConfigError "WHERE: missing key 'seed' ..." naming every key missing
// (a record from before headers had none of them), or a bad value.
[[nodiscard]] RecordHeader parse_record_header(const nlohmann::json& header, const std::string& where);

}  // namespace hilbench
