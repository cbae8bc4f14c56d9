// Fuzzes what `hilbench identify` reads as an experiment: the input is the file, read as identify's
// load_experiment reads it, a packet record (serve/tap --record, a scenario's record.csv) when it starts
// with the record header, else a plain CSV of input and measured columns; once against the AeroShield and
// once against the Furuta (encoder counters, counts per turn from the plant), with the default channels.
// A clean refusal is a ConfigError naming the file, line and column; anything else escaping is a finding.
#include <cstdint>
#include <vector>

#include "device/device_spec.hpp"
#include "fuzz_support.hpp"
#include "identify/record_experiment.hpp"

namespace {
std::vector<hilbench::DeviceSpec> devices;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  devices.push_back(hilbench::load_device_spec("aeroshield"));
  devices.push_back(hilbench::load_device_spec("furuta-seed000"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  const auto file = fuzz::Scratch::instance().write("experiment.csv", fuzz::text(data, size));
  for (const DeviceSpec& device : devices) {
    fuzz::refused_cleanly_or_ran("identify csv", [&] {
      const IdentExperiment e = is_packet_record(file) ? read_record_experiment(file, device, {})
                                                       : read_csv_experiment(file, *device.plant.model, 0.01, {});
      if (e.samples() != e.input_start_s.size() || e.inputs.size() != e.samples()) {
        fuzz::finding("identify csv", "an experiment whose inputs and samples differ in number");
      }
      for (const MeasuredChannel& c : e.channels) {
        if (c.values.size() != e.samples()) fuzz::finding("identify csv", "channel " + c.column + " has another number of samples");
      }
    });
  }
  return 0;
}
