// Fuzzes protocol files (fixtures/protocols/NAME.json: the bytes of both directions, shared with the
// clients): the input is a protocol file, loaded on its own by load_protocol, its layouts used as a host
// uses them (a packet of zeros encoded and decoded to JSON, a text line encoded and parsed back), and then
// as the protocol of each device (a copy of each device file naming it, behind a copy of its plant), loaded
// by load_device_spec as serve loads a plant, built and run for a moment (device_exercise.hpp). A clean
// refusal is a ConfigError naming the file and key; anything else escaping is a finding.
#include <cstdint>
#include <string>
#include <vector>

#include "device/device_spec.hpp"
#include "device_exercise.hpp"
#include "fixture_copies.hpp"
#include "fuzz_support.hpp"
#include "protocol/packet_codec.hpp"
#include "protocol/text_line_layout.hpp"

namespace {
std::vector<std::string> plants;  // plant copies -> device copies naming "protocol.json"
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using namespace hilbench::fuzz;
  silence_streams();
  for (const char* plant : kDevicePlants) {
    const std::string device = device_of(plant);
    (void)copy_fixture("devices", device, "protocol", "protocol.json", "device-" + device + ".json");
    plants.push_back(copy_fixture("plants", plant, "device", "device-" + device + ".json", std::string("plant-") + plant + ".json").string());
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  const auto file = fuzz::Scratch::instance().write("protocol.json", fuzz::text(data, size));
  const bool loaded = fuzz::refused_cleanly_or_ran("protocol file", [&] {
    const ProtocolSpec spec = load_protocol(file.string());
    for (const PacketLayout* layout : {&spec.command, &spec.telemetry}) {
      PacketBuffer packet(*layout);
      for (std::size_t i = 0; i < layout->fields().size(); ++i) packet.set_number(i, 1.0);
      (void)packet.to_json().dump();
    }
    if (spec.telemetry_line) {
      TextLine line(*spec.telemetry_line);
      for (std::size_t i = 0; i < spec.telemetry_line->fields().size(); ++i) line.set_number(i, 1.5);
      line.parse(line.encode());
    }
  });
  if (!loaded) return 0;
  for (const std::string& plant : plants) {
    fuzz::refused_cleanly_or_ran("protocol file", [&] { fuzz::exercise_device(load_device_spec(plant)); });
  }
  return 0;
}
