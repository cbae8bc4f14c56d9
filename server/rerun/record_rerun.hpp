#pragma once
// `hilbench rerun`: rebuilds the device a packet record was made with (its header), feeds its journal of
// engine inputs back in order, with no wall clock and no host (as fast as it computes, like lockstep),
// and compares every packet the rerun's MCU sends with the record's row of the same index: the command
// it answered, the telemetry bytes and their decoded fields, the firmware's recorded values (the true
// angle, ...) and the modelled times. Wall-clock columns are the host's and the OS's, not the
// device's, and are not compared.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "record_file.hpp"

namespace hilbench {

struct RerunOptions {
  std::string plant;                       // "" = the header's; else must have the header's plant hash
  double tolerance = 0.0;                  // every decoded or recorded value, absolute
  std::map<std::string, double> field_tolerance;  // per column, overriding `tolerance`
  double time_tolerance_us = 0.0;          // the modelled time columns
};

struct RerunDifference {
  std::uint64_t packet = 0;
  std::size_t line = 0;     // the record's line (0: the packet has no row)
  std::string field;        // a column, "tx_hex byte K (field F)", "row"
  std::string recorded, rerun;
};

struct RerunReport {
  std::size_t packets_compared = 0;
  std::size_t packets_differing = 0;
  std::size_t within_tolerance = 0;  // values that differed but within the tolerance
  std::size_t inputs = 0;
  double wall_s = 0.0;
  std::optional<RerunDifference> first;
  std::string warning;  // recorded by another hilbench version or revision; "" none
  [[nodiscard]] bool identical() const { return !first.has_value(); }
  [[nodiscard]] nlohmann::json to_json() const;
};

// ConfigError when the record cannot be rerun here (another plant, a changed preset, a bad journal).
[[nodiscard]] RerunReport rerun_record(const RecordFile& record, const RerunOptions& options);

}  // namespace hilbench
