// hilbench rerun RECORD.csv: a bug record replayed (rerun/record_rerun.hpp). Exit 0 when every packet is
// the recorded one (or within --tolerance), 1 naming the first difference, 2 when the record cannot be
// rerun (no header, another plant, a bad line).
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "core/json_wire.hpp"
#include "core/text.hpp"
#include "rerun/record_rerun.hpp"

namespace hilbench {
namespace {

double tolerance_value(const std::string& text, const std::string& what) {
  const auto v = parse_finite_double(text);
  if (!v || *v < 0) throw cli::UsageError("hilbench rerun: " + what + ": expected a non-negative number, got '" + text + "'");
  return *v;
}

RerunOptions rerun_options(const cli::ParsedOptions& options) {
  RerunOptions o;
  if (options.has("plant")) o.plant = options.get("plant");
  // --tolerance X (every value) or NAME=X (one column), repeated or comma-separated.
  for (const std::string& arg : options.all("tolerance")) {
    std::size_t start = 0;
    while (start <= arg.size()) {
      const std::size_t comma = std::min(arg.find(',', start), arg.size());
      const std::string item = arg.substr(start, comma - start);
      start = comma + 1;
      if (item.empty()) continue;
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos) {
        o.tolerance = tolerance_value(item, "--tolerance");
      } else {
        o.field_tolerance[item.substr(0, eq)] = tolerance_value(item.substr(eq + 1), "--tolerance " + item.substr(0, eq));
      }
    }
  }
  if (options.has("time-tolerance-us")) o.time_tolerance_us = tolerance_value(options.get("time-tolerance-us"), "--time-tolerance-us");
  return o;
}

int run_rerun(const cli::ParsedOptions& options) {
  if (options.positional().size() != 1) throw cli::UsageError("hilbench rerun: expected one RECORD.csv (a serve --record file or a scenario's record.csv)");
  const std::string file = options.positional().front();
  const RerunOptions o = rerun_options(options);
  const RecordFile record = read_record_file(file);
  const RerunReport report = rerun_record(record, o);
  if (!report.warning.empty()) std::cerr << "hilbench rerun: " << report.warning << std::endl;
  const std::string clock = record.header.options.lockstep_ts_s > 0 ? "lockstep" : "real-clock";
  if (options.has("json")) std::cout << wire_json(report.to_json()) << std::endl;  // a difference quotes the record's bytes
  if (report.identical()) {
    std::printf("rerun %s: %zu packets %s (%s record of plant %s, seed %llu, %zu inputs replayed in %.3f s)\n", file.c_str(),
                report.packets_compared, report.within_tolerance > 0 ? "within tolerance" : "identical", clock.c_str(),
                record.header.plant.c_str(), static_cast<unsigned long long>(record.header.options.seed), report.inputs, report.wall_s);
    if (report.within_tolerance > 0) std::printf("rerun: %zu values differed within the tolerance\n", report.within_tolerance);
    return 0;
  }
  const RerunDifference& d = *report.first;
  std::printf("rerun %s: packet %llu%s, %s: recorded %s, rerun %s (%zu of %zu packets differ)\n", file.c_str(),
              static_cast<unsigned long long>(d.packet), d.line > 0 ? (" (line " + std::to_string(d.line) + ")").c_str() : "",
              d.field.c_str(), d.recorded.c_str(), d.rerun.c_str(), report.packets_differing, report.packets_compared);
  return 1;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "rerun",
    .summary = "replay a packet record (serve --record, a scenario's record.csv) and compare every packet",
    .positional = "RECORD.csv",
    .description =
        "Rebuilds the device from the record's header (plant, its hash, seed, options, clock), feeds the\n"
        "journal of everything that reached its MCU (opens, host bytes at their instants, resets, control\n"
        "requests) back in order with no wall clock and no host, and compares each packet with the row of\n"
        "the same index: command, telemetry bytes and fields, recorded firmware values, modelled times\n"
        "(wall-clock columns are not the device's and are not compared). A real-clock record reruns the\n"
        "same way, as fast as it computes. Exit 0: identical (or within --tolerance); 1: the first\n"
        "difference named (packet, line, field, both values); 2: the record cannot be rerun (no header,\n"
        "another plant or a changed preset, a bad line), with what is missing or wrong.",
    .options = {{"plant", "NAME|FILE", "the plant to rerun on (its hash must be the header's); default the header's", ""},
                {"tolerance", "X|NAME=X", "allowed absolute difference of every value, or of one column (repeatable, comma-separated)", "",
                 true},
                {"time-tolerance-us", "US", "allowed difference of the modelled times (cmd_arrival_model_s, reply_done_model_s)", ""},
                {"json", "", "also print the report as one JSON line", ""}},
    .max_positional = 1,
    .run = run_rerun,
});

}  // namespace
}  // namespace hilbench
