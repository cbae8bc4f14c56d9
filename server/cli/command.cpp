#include "command.hpp"

#include <algorithm>
#include <stdexcept>

namespace hilbench::cli {

CommandRegistry& CommandRegistry::instance() {
  static CommandRegistry registry;
  return registry;
}

bool CommandRegistry::add(Command command) {
  if (find(command.name) != nullptr) throw std::logic_error("command registered twice: " + command.name);
  commands_.push_back(std::move(command));
  std::sort(commands_.begin(), commands_.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return true;
}

const Command* CommandRegistry::find(const std::string& name) const {
  const auto it = std::find_if(commands_.begin(), commands_.end(), [&](const auto& c) { return c.name == name; });
  return it == commands_.end() ? nullptr : &*it;
}

std::string format_command_help(const Command& command) {
  std::string out = "usage: hilbench " + command.name + (command.synopsis.empty() ? "" : " " + command.synopsis) +
                    "\n\n" + command.summary + "\n";
  if (!command.description.empty()) out += "\n" + command.description + "\n";
  out += "\noptions:\n" + format_option_help(command.options);
  return out;
}

}  // namespace hilbench::cli
