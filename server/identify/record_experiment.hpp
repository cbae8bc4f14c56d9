#pragma once
// A packet record (`serve --record`, `tap --record`, a scenario's record.csv) as an identification
// experiment: the device's bytes turned back into what the plant saw and what its sensors read.
//  - time base: the telemetry's own microsecond clock (`control_time`: right after the actuator write),
//    so a lockstep run, a real-clock run and a tap on a real rig are read alike, unwrapped past 2^32 µs;
//  - input: the record's column named as the plant input if the firmware wrote one (serve), else the
//    command decoded the way the firmware does (AeroShield: percent → PWM byte → RMS volts; encoder_motor:
//    the command is the input named by the device file's actuator);
//  - measured: the AeroShield's `output` (degrees) as θ, the encoder counters of the device file as their
//    angles (counts_per_turn from the plant), both about the hanging rest where the firmware zeroes them;
//    sampled when the firmware latches them (the AS5600 part-way into its I²C read).
// The last boot's packets are used (a reset starts a new experiment from rest).
#include <filesystem>
#include <vector>

#include "device/device_spec.hpp"
#include "ident_experiment.hpp"

namespace hilbench {

// Whether the file starts with a packet record's header line.
[[nodiscard]] bool is_packet_record(const std::filesystem::path& file);

[[nodiscard]] IdentExperiment read_record_experiment(const std::filesystem::path& file, const DeviceSpec& device,
                                                     const std::vector<ChannelRequest>& requests);

}  // namespace hilbench
