// Fuzzes the CSV that `hilbench sim --input` and `hilbench fit --record` read: the input is the file,
// given to the registered commands with their defaults (the AeroShield preset, dt 0.01 s), parsed and run
// exactly as main() does, the trajectory written to /dev/null. A clean refusal is a ConfigError naming the
// file, line and column (or a UsageError); any other exception escaping a command is a finding (main would
// print it as "error: what()" without saying where).
#include <cstdint>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "fuzz_support.hpp"

namespace {

void run_command(const std::string& name, const std::vector<std::string>& args) {
  const auto* command = hilbench::cli::CommandRegistry::instance().find(name);
  if (command == nullptr) hilbench::fuzz::finding("sim/fit csv", "no command " + name);
  const auto options = hilbench::cli::parse_options("hilbench " + name, command->options, args, command->max_positional);
  (void)command->run(options);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  const std::string file = fuzz::Scratch::instance().write("input.csv", fuzz::text(data, size)).string();
  fuzz::refused_cleanly_or_ran("sim csv", [&] { run_command("sim", {"--input", file, "--out", "/dev/null"}); });
  fuzz::refused_cleanly_or_ran("fit csv", [&] { run_command("fit", {"--record", file}); });
  return 0;
}
