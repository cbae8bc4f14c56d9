// Fuzzes device files (fixtures/devices/NAME.json: protocol, firmware and the firmware's settings): the
// input is a device file beside a copy of each device's plant preset that names it, and each of those four
// plants is loaded with it by load_device_spec as serve loads a plant (the firmware's own table reads its
// settings), then built and run for a moment (device_exercise.hpp). A clean refusal is a ConfigError
// naming the file and key; anything else escaping is a finding.
#include <cstdint>
#include <string>
#include <vector>

#include "device/device_spec.hpp"
#include "device_exercise.hpp"
#include "fixture_copies.hpp"
#include "fuzz_support.hpp"

namespace {
std::vector<std::string> plants;  // the copies naming "device.json"
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  for (const char* plant : hilbench::fuzz::kDevicePlants) {
    plants.push_back(hilbench::fuzz::copy_fixture("plants", plant, "device", "device.json", std::string("plant-") + plant + ".json").string());
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  (void)fuzz::Scratch::instance().write("device.json", fuzz::text(data, size));
  for (const std::string& plant : plants) {
    fuzz::refused_cleanly_or_ran("device file", [&] { fuzz::exercise_device(load_device_spec(plant)); });
  }
  return 0;
}
