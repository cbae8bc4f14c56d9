#pragma once
// A firmware's configuration declared once, as a table in the spirit of ArduPilot's AP_GROUPINFO: every
// key of the device file names the struct field it sets, its range, unit and meaning. The same table
// reads the file (unknown sections and keys refused, each value checked, "FILE: timing.i2c_read_us:
// expected a number in [0, 1e+09], got -3"), documents the firmware (`hilbench devices --show NAME`), and
// gives the defaults: they are the struct's own initialisers, so no key is spelled twice.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"

namespace hilbench {

// The upper bound of a duration or size that has no natural one (a key's range is still checked).
inline constexpr double kConfigMax = 1e9;

// One key as documentation (the same for every config type).
struct ConfigKeyDoc {
  std::string section;  // "" for a top-level key
  std::string key;
  std::string type;     // "number", "integer", "boolean", "string"
  std::string range;    // "[0, 1]", "" when unbounded
  std::string unit;
  std::string fallback; // the default, as text
  std::string meaning;
};

template <typename Config>
struct ConfigKey {
  using Field = std::variant<double Config::*, int Config::*, bool Config::*, std::string Config::*>;
  const char* section;  // "" for a top-level key
  const char* key;
  Field field;
  double min = -INFINITY, max = INFINITY;  // numbers and integers
  const char* unit = "";
  const char* meaning = "";
  const char* choices = "";                // strings: the allowed values, "a|b|c" ("": any)
};

template <typename Config>
class ConfigTable {
 public:
  // `custom`: keys the table does not describe (an array of encoder channels) with their own parser,
  // called with the key's value and its path; their names are listed so that they are not refused.
  struct CustomKey {
    const char* section;
    const char* key;
    std::function<void(const nlohmann::json&, const std::string&, Config&)> parse;
    ConfigKeyDoc doc;
  };

  ConfigTable(std::vector<ConfigKey<Config>> keys, std::vector<CustomKey> custom = {})
      : keys_(std::move(keys)), custom_(std::move(custom)) {}

  // Reads `object` (the device file's top level, without the keys the caller owns: `reserved`) into a
  // default-constructed Config. `where` is "FILE:".
  [[nodiscard]] Config read(const nlohmann::json& object, const std::vector<std::string>& reserved, const std::string& where) const {
    Config c;
    std::vector<std::string> top = reserved;
    for (const auto& section : sections()) top.push_back(section);
    reject_unknown_keys(object, top, where);
    for (const auto& section : sections()) {
      if (!is_section(section)) continue;  // a top-level key
      if (object.contains(section)) {
        require_object(object.at(section), key_path(where, section));
        reject_unknown_keys(object.at(section), keys_of(section), key_path(where, section));
      }
    }
    for (const auto& k : keys_) {
      const nlohmann::json* value = find(object, k.section, k.key);
      if (value != nullptr) set(c, k, *value, path(where, k.section, k.key));
    }
    for (const auto& k : custom_) {
      const nlohmann::json* value = find(object, k.section, k.key);
      if (value != nullptr) k.parse(*value, path(where, k.section, k.key), c);
    }
    return c;
  }

  [[nodiscard]] std::vector<ConfigKeyDoc> docs() const {
    static const Config defaults{};  // (static: GCC 12 misreads an automatic one as uninitialised in the unused visit branches)
    std::vector<ConfigKeyDoc> out;
    for (const auto& k : keys_) out.push_back(doc(k, defaults));
    for (const auto& k : custom_) out.push_back(k.doc);
    return out;
  }

 private:
  // The top-level names: the sections, and the keys that sit at the top level ("" section).
  [[nodiscard]] std::vector<std::string> sections() const {
    std::vector<std::string> out;
    const auto add = [&](const char* section, const char* key) {
      const std::string name = *section != 0 ? section : key;
      for (const auto& s : out) {
        if (s == name) return;
      }
      out.push_back(name);
    };
    for (const auto& k : keys_) add(k.section, k.key);
    for (const auto& k : custom_) add(k.section, k.key);
    return out;
  }
  [[nodiscard]] bool is_section(const std::string& name) const {
    for (const auto& k : keys_) {
      if (name == k.section) return true;
    }
    for (const auto& k : custom_) {
      if (name == k.section) return true;
    }
    return false;
  }
  [[nodiscard]] std::vector<std::string> keys_of(const std::string& section) const {
    std::vector<std::string> out;
    for (const auto& k : keys_) {
      if (section == k.section) out.push_back(k.key);
    }
    for (const auto& k : custom_) {
      if (section == k.section) out.push_back(k.key);
    }
    return out;
  }
  static const nlohmann::json* find(const nlohmann::json& object, const char* section, const char* key) {
    const nlohmann::json* parent = &object;
    if (*section != 0) {
      const auto it = object.find(section);
      if (it == object.end()) return nullptr;
      parent = &*it;
    }
    const auto it = parent->find(key);
    return it == parent->end() ? nullptr : &*it;
  }
  static std::vector<std::string> split_choices(const char* choices) {
    std::vector<std::string> out;
    std::string current;
    for (const char* p = choices; *p != 0; ++p) {
      if (*p == '|') {
        out.push_back(current);
        current.clear();
      } else {
        current += *p;
      }
    }
    if (!current.empty()) out.push_back(current);
    return out;
  }
  static std::string path(const std::string& where, const char* section, const char* key) {
    return *section != 0 ? key_path(key_path(where, section), key) : key_path(where, key);
  }
  static void set(Config& c, const ConfigKey<Config>& k, const nlohmann::json& value, const std::string& where) {
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(c.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            c.*member = require_number_in(value, k.min, k.max, where);
          } else if constexpr (std::is_same_v<T, int>) {
            const double v = require_number_in(value, k.min, k.max, where);
            if (v != std::floor(v)) fail_at(where, "expected an integer, got " + value.dump());
            c.*member = static_cast<int>(v);
          } else if constexpr (std::is_same_v<T, bool>) {
            c.*member = require_boolean(value, where);
          } else {
            const std::string s = require_string_value(value, where);
            const std::vector<std::string> choices = split_choices(k.choices);
            if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
              fail_at(where, "expected one of " + join(choices) + ", got \"" + s + "\"");
            }
            c.*member = s;
          }
        },
        k.field);
  }
  static ConfigKeyDoc doc(const ConfigKey<Config>& k, const Config& defaults) {
    ConfigKeyDoc d{k.section, k.key, "", "", k.unit, "", k.meaning};
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(defaults.*member)>;  // defaults is const: T was const int, and every key fell to the string branch
          if constexpr (std::is_same_v<T, bool>) {
            d.type = "boolean";
            d.fallback = defaults.*member ? "true" : "false";
          } else if constexpr (std::is_arithmetic_v<T>) {
            // Every numeric field, not only int and double: an unsigned one fell to the string branch,
            // where `string = 400` is operator=(char) (UBSan under clang: 400 is not a char).
            d.type = std::is_floating_point_v<T> ? "number" : "integer";
            d.fallback = format_number(static_cast<double>(defaults.*member));
            if (std::isfinite(k.min) || std::isfinite(k.max)) {
              d.range = "[" + (std::isfinite(k.min) ? format_number(k.min) : std::string("-inf")) + ", " +
                        (std::isfinite(k.max) ? format_number(k.max) : std::string("inf")) + "]";
            }
          } else {
            static_assert(std::is_same_v<T, std::string>, "a config field is a number, a boolean or a string");
            d.type = "string";
            d.fallback = defaults.*member;
            d.range = join(split_choices(k.choices), " | ");
          }
        },
        k.field);
    return d;
  }

  std::vector<ConfigKey<Config>> keys_;
  std::vector<CustomKey> custom_;
};

}  // namespace hilbench
