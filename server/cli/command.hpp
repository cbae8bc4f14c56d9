#pragma once
// Subcommands register themselves from their own file, like plant models: `hilbench SUB` finds them here.
#include <functional>
#include <string>
#include <vector>

#include "core/registry.hpp"
#include "options.hpp"

namespace hilbench::cli {

struct Command {
  static constexpr std::string_view registry_kind = "command";
  std::string name;
  std::string summary;
  // The usage line is generated from the option table, so it cannot drift from it: positional words
  // first, then every option in table order, bracketed unless listed in `required`; the options of one
  // `alternatives` group share a bracket ("[--link PATH | --attach TTY | --tcp HOST:PORT]").
  std::string positional = {};                    // e.g. "FILE.json", "DIR|FILE.json..."
  std::vector<std::string> required = {};         // options (or any member of a group) shown unbracketed
  std::vector<std::vector<std::string>> alternatives = {};
  std::string description;         // paragraphs shown by --help after the synopsis
  std::vector<OptionSpec> options;
  std::size_t max_positional = 0;
  std::function<int(const ParsedOptions&)> run;
};

using CommandRegistry = Registry<Command>;

// "usage: hilbench serve [--plant NAME] ...", wrapped at 110 columns.
[[nodiscard]] std::string format_synopsis(const Command& command);
[[nodiscard]] std::string format_command_help(const Command& command);

}  // namespace hilbench::cli
