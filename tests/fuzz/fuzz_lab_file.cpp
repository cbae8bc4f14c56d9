// Fuzzes lab files (`hilbench lab LAB.json`): the input is the file, read by read_lab_file, which parses
// every seat and checks the lab across seats (names, links, ports, tokens, plants) before any seat starts.
// The seats are not started (each would open a pty or a port). A clean refusal is a ConfigError naming the
// file, the seat and the key; anything else escaping is a finding.
#include <cstdint>

#include "fuzz_support.hpp"
#include "lab/lab_spec.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  const auto file = fuzz::Scratch::instance().write("lab.json", fuzz::text(data, size));
  fuzz::refused_cleanly_or_ran("lab file", [&] { (void)read_lab_file(file); });
  return 0;
}
