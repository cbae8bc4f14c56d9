#pragma once
// A small declarative command-line parser: every subcommand declares its options once, and the same
// table drives parsing, validation messages and --help. Errors are UsageError, printed as one line with
// exit code 2.
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace hilbench::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;          // long name without dashes, e.g. "plant"
  std::string value_name;    // e.g. "NAME"; empty for a flag
  std::string help;
  std::string default_value; // shown in --help and returned by get() when absent; empty = none
  bool repeatable = false;
};

class ParsedOptions {
 public:
  [[nodiscard]] bool has(const std::string& name) const;
  // The last value given, or the declared default; UsageError if neither exists.
  [[nodiscard]] std::string get(const std::string& name) const;
  [[nodiscard]] std::optional<std::string> find(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> all(const std::string& name) const;
  [[nodiscard]] double get_double(const std::string& name) const;
  [[nodiscard]] long long get_integer(const std::string& name) const;
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }

 private:
  friend ParsedOptions parse_options(const std::string&, std::span<const OptionSpec>, std::span<const std::string>, std::size_t);
  const OptionSpec* spec(const std::string& name) const;
  std::string command_;
  std::span<const OptionSpec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

// Parses "--name VALUE", "--name=VALUE" and flags; at most `max_positional` positional arguments.
[[nodiscard]] ParsedOptions parse_options(const std::string& command, std::span<const OptionSpec> specs,
                                          std::span<const std::string> args, std::size_t max_positional);

// "--plant NAME", "-j N" (a one-letter option is spelled with one dash; both spellings are accepted).
[[nodiscard]] std::string option_spelling(const OptionSpec& spec);
[[nodiscard]] std::string format_option_help(std::span<const OptionSpec> specs);


}  // namespace hilbench::cli
