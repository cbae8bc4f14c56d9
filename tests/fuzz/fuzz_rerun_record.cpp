// Fuzzes the packet record `hilbench rerun FILE.csv` reads: the input is the record, read by
// read_record_file (its header, its journal of engine inputs, its packet rows) and rerun by rerun_record
// with the command's defaults (the header's plant, exact comparison): the device rebuilt from the header,
// the journal fed back, every packet compared. A record whose rerun differs is a report, not an error; a
// clean refusal is a ConfigError naming the file and line; anything else escaping is a finding.
#include <cstdint>

#include "core/json_wire.hpp"
#include "fuzz_support.hpp"
#include "rerun/record_rerun.hpp"

namespace {
constexpr hilbench::BenchNs kMaxRerunDeviceNs = 600'000'000'000;
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  const auto file = fuzz::Scratch::instance().write("record.csv", fuzz::text(data, size));
  fuzz::refused_cleanly_or_ran("rerun record", [&] {
    const RecordFile record = read_record_file(file);
    // A record of hours of device time is real work, not a hang (a Balboa listened to for 5.6 h reruns in
    // a minute under ASan): past 10 minutes of device time the input is read, not rerun, so that one
    // fuzzed time stamp does not turn into a timeout. The long rerun that once found a bug is a test
    // (Rerun.ABalboaListenedToForHoursWrapsItsAngleAsTheDeviceDoes).
    for (const JournalEntry& entry : record.journal) {
      if (entry.input.t > kMaxRerunDeviceNs) return;
    }
    (void)wire_json(rerun_record(record, RerunOptions{}).to_json());  // as rerun --json prints it
  });
  return 0;
}
