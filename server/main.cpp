// hilbench: one executable, subcommands registered by the files in server/commands/.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "core/config_error.hpp"

namespace {

void print_usage(std::ostream& out) {
  out << "usage: hilbench COMMAND [OPTIONS]\n\n"
         "A hardware-in-the-loop bench that emulates pendulum lab devices.\n\ncommands:\n";
  std::size_t width = 0;
  for (const auto& c : hilbench::cli::CommandRegistry::instance().entries()) width = std::max(width, c.name.size());
  for (const auto& c : hilbench::cli::CommandRegistry::instance().entries()) {
    std::string name = "  " + c.name;
    name.resize(width + 4, ' ');
    out << name << c.summary << "\n";
  }
  out << "\n'hilbench COMMAND --help' lists a command's options.\n";
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f, RLIMIT_FSIZE) reached by a write would kill the process with SIGXFSZ:
  // a server recording to a limited disk would vanish mid-session. Ignored, the write fails with EFBIG
  // instead and the writer says so and goes on (--record: docs/reliability.md#faults-survived).
  std::signal(SIGXFSZ, SIG_IGN);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(std::cout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "hilbench 0.1.0\n";
    return 0;
  }
  const auto* command = hilbench::cli::CommandRegistry::instance().find(args[0]);
  if (command == nullptr) {
    std::cerr << "hilbench: unknown command '" << args[0] << "' (run 'hilbench --help' for the list)\n";
    return 2;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const auto& a : rest) {
    if (a == "--help" || a == "-h") {
      std::cout << hilbench::cli::format_command_help(*command);
      return 0;
    }
  }
  try {
    const auto options = hilbench::cli::parse_options("hilbench " + command->name, command->options, rest,
                                                      command->max_positional);
    return command->run(options);
  } catch (const hilbench::cli::UsageError& e) {
    std::cerr << e.what() << "\n";  // already "hilbench SUB: ..."
    return 2;
  } catch (const hilbench::ConfigError& e) {
    std::cerr << "hilbench " << command->name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hilbench " << command->name << ": error: " << e.what() << "\n";
    return 1;
  }
}
