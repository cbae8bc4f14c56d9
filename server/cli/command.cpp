#include "command.hpp"

#include <algorithm>
#include <stdexcept>

namespace hilbench::cli {

namespace {

const OptionSpec* find_option(const Command& command, const std::string& name) {
  for (const auto& o : command.options) {
    if (o.name == name) return &o;
  }
  throw std::logic_error("command " + command.name + ": synopsis names option '" + name + "', which is not in its table");
}

}  // namespace

std::string format_synopsis(const Command& command) {
  const auto is_required = [&](const std::string& name) {
    return std::find(command.required.begin(), command.required.end(), name) != command.required.end();
  };
  std::vector<std::string> words;
  if (!command.positional.empty()) words.push_back(command.positional);
  std::vector<std::string> done;
  for (const auto& o : command.options) {
    if (std::find(done.begin(), done.end(), o.name) != done.end()) continue;
    const std::vector<std::string>* group = nullptr;
    for (const auto& g : command.alternatives) {
      if (std::find(g.begin(), g.end(), o.name) != g.end()) group = &g;
    }
    const std::vector<std::string> members = group ? *group : std::vector<std::string>{o.name};
    std::string text;
    bool required = false;
    for (const auto& m : members) {
      text += (text.empty() ? "" : " | ") + option_spelling(*find_option(command, m));
      required = required || is_required(m);
      done.push_back(m);
    }
    words.push_back(required ? text : "[" + text + "]");
  }
  for (const auto& r : command.required) (void)find_option(command, r);
  const std::string head = "usage: hilbench " + command.name;
  std::string out = head, line = head;
  for (const auto& w : words) {
    if (line.size() + 1 + w.size() > 110 && line.size() > head.size()) {
      out += "\n" + std::string(7, ' ');
      line = std::string(7, ' ');
    } else {
      out += " ";
      line += " ";
    }
    out += w;
    line += w;
  }
  return out;
}

std::string format_command_help(const Command& command) {
  std::string out = format_synopsis(command) + "\n\n" + command.summary + "\n";
  if (!command.description.empty()) out += "\n" + command.description + "\n";
  out += "\noptions:\n" + format_option_help(command.options);
  return out;
}

}  // namespace hilbench::cli
