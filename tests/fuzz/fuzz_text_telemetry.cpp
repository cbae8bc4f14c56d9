// Fuzzes the text-line telemetry a host reads (the Balboa sketch's tab-separated lines; a protocol file's
// "format": "text"): the input is the bytes a device printed, in pieces of any size, split into lines by
// the tap's PacketFramer (the device side of a tapped line) and each line parsed back by TextLine::parse as
// a listening host does, with two layouts: the shipped balboa-text protocol's and a comma-separated one
// with int and float fields.
//
// Input: [mode] then the device's bytes. mode bit 0: the second layout; bit 1: the framer expects a reset
// (banner, then a boot packet) first; bits 2-7: the piece size - 1.
// Findings besides crashes: a parse that throws anything but std::invalid_argument (its contract), and a
// failed parse that changed the values (a host keeps the last good line's values when a line is bad).
#include <cstdint>
#include <optional>
#include <vector>

#include "fuzz_support.hpp"
#include "protocol/packet_layout.hpp"
#include "protocol/text_line_layout.hpp"
#include "tap/packet_framer.hpp"

namespace {
std::vector<hilbench::ProtocolSpec> protocols;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using namespace hilbench;
  fuzz::silence_streams();
  protocols.push_back(load_protocol("balboa-text"));
  ProtocolSpec csv = protocols.front();
  csv.name = "fuzz-csv";
  csv.banner = "boot\r\n";
  csv.telemetry_line = TextLineLayout("fuzz-csv.telemetry",
                                      {{"count", TextFieldType::integer, 0, "", ""},
                                       {"angle", TextFieldType::float_value, 4, "", ""},
                                       {"speed", TextFieldType::float_value, 1, "", ""}},
                                      ",", "\n");
  protocols.push_back(csv);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  if (size == 0) return 0;
  const ProtocolSpec& protocol = protocols[data[0] & 1];
  const std::size_t piece = (data[0] >> 2) + 1u;
  TextLine line(*protocol.telemetry_line);
  std::vector<double> good(protocol.telemetry_line->fields().size(), 0.0);
  PacketFramer framer(protocol, [&](PacketRecord&& r) {
    const std::string text(r.telemetry.begin(), r.telemetry.end());
    try {
      line.parse(text);
      for (std::size_t i = 0; i < good.size(); ++i) good[i] = line.get_number(i);
    } catch (const std::invalid_argument&) {
      for (std::size_t i = 0; i < good.size(); ++i) {
        const double v = line.get_number(i);
        if (!(v == good[i] || (v != v && good[i] != good[i]))) {
          fuzz::finding("text telemetry", "a line that did not parse changed field " + protocol.telemetry_line->fields()[i].name);
        }
      }
    }
  });
  if ((data[0] & 2) != 0) framer.device_reset();
  fuzz::refused_cleanly_or_ran("text telemetry", [&] {
    for (std::size_t at = 1; at < size; at += piece) framer.from_device(fuzz::bytes(data + at, std::min(piece, size - at)), static_cast<BenchNs>(at));
  });
  return 0;
}
