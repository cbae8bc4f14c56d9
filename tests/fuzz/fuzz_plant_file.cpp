// Fuzzes plant files (`serve --plant FILE.json`, `sim`, `fit`, a scenario's or a lab seat's plant): the
// input is the file, loaded with the device it names (a preset, or a path beside it that does not exist)
// by load_device_spec as serve loads it, then built and run for a moment (device_exercise.hpp). A clean
// refusal is a ConfigError naming the file and key; anything else escaping is a finding.
#include <cstdint>

#include "device/device_spec.hpp"
#include "device_exercise.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  const auto file = fuzz::Scratch::instance().write("plant.json", fuzz::text(data, size));
  fuzz::refused_cleanly_or_ran("plant file", [&] { fuzz::exercise_device(load_device_spec(file.string())); });
  return 0;
}
