#include "options.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "core/text.hpp"

namespace hilbench::cli {

const OptionSpec* ParsedOptions::spec(const std::string& name) const {
  for (const auto& s : specs_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool ParsedOptions::has(const std::string& name) const { return values_.contains(name); }

std::optional<std::string> ParsedOptions::find(const std::string& name) const {
  if (const auto it = values_.find(name); it != values_.end() && !it->second.empty()) return it->second.back();
  if (const auto* s = spec(name); s != nullptr && !s->default_value.empty()) return s->default_value;
  return std::nullopt;
}

std::string ParsedOptions::get(const std::string& name) const {
  if (auto v = find(name)) return *v;
  throw UsageError(command_ + ": missing required option --" + name);
}

std::vector<std::string> ParsedOptions::all(const std::string& name) const {
  if (const auto it = values_.find(name); it != values_.end()) return it->second;
  return {};
}

double ParsedOptions::get_double(const std::string& name) const {
  const std::string text = get(name);
  const auto value = parse_finite_double(text);
  if (!value) throw UsageError(command_ + ": --" + name + ": expected a number, got '" + text + "'");
  return *value;
}

long long ParsedOptions::get_integer(const std::string& name) const {
  const std::string text = get(name);
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    throw UsageError(command_ + ": --" + name + ": expected an integer, got '" + text + "'");
  }
  return value;
}

ParsedOptions parse_options(const std::string& command, std::span<const OptionSpec> specs,
                            std::span<const std::string> args, std::size_t max_positional) {
  ParsedOptions out;
  out.command_ = command;
  out.specs_ = specs;
  bool only_positional = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    // A one-letter option may also be written with one dash, as make's and ctest's -j N.
    const bool short_alias = !only_positional && args[i].size() == 2 && args[i][0] == '-' && out.spec(args[i].substr(1)) != nullptr;
    const std::string arg = short_alias ? "-" + args[i] : args[i];
    if (only_positional || arg.size() < 2 || arg.rfind("--", 0) != 0) {
      if (!only_positional && arg.size() >= 2 && arg[0] == '-' && !parse_finite_double(arg)) {
        throw UsageError(command + ": unknown option '" + arg + "' (options start with --; see --help)");
      }
      if (out.positional_.size() >= max_positional) {
        throw UsageError(command + ": unexpected argument '" + arg + "'");
      }
      out.positional_.push_back(arg);
      continue;
    }
    if (arg == "--") {
      only_positional = true;
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const OptionSpec* spec = out.spec(name);
    if (spec == nullptr) throw UsageError(command + ": unknown option '--" + name + "' (see " + command + " --help)");
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError(command + ": option --" + name + " takes no value");
      out.values_[name].push_back("1");
      continue;
    }
    std::string value;
    if (inline_value) {
      value = *inline_value;
    } else {
      if (i + 1 >= args.size()) throw UsageError(command + ": option --" + name + " needs a value " + spec->value_name);
      value = args[++i];
    }
    auto& slot = out.values_[name];
    if (!slot.empty() && !spec->repeatable) throw UsageError(command + ": option --" + name + " given twice");
    slot.push_back(value);
  }
  return out;
}

std::string option_spelling(const OptionSpec& spec) {
  return (spec.name.size() == 1 ? "-" : "--") + spec.name + (spec.value_name.empty() ? "" : " " + spec.value_name);
}

std::string format_option_help(std::span<const OptionSpec> specs) {
  std::ostringstream out;
  for (const auto& s : specs) {
    std::string left = "  " + option_spelling(s);
    if (left.size() < 28) left.resize(28, ' ');
    else left += "\n" + std::string(28, ' ');
    out << left << s.help;
    if (!s.default_value.empty()) out << " (default: " << s.default_value << ")";
    if (s.repeatable) out << " (repeatable)";
    out << "\n";
  }
  out << "  --help                    show this help\n";
  return out.str();
}

}  // namespace hilbench::cli
