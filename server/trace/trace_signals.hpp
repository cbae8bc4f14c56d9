#pragma once
// --vcd-signals LIST: which groups of signals a --vcd file carries. Each bench offers its own groups
// (`hilbench firmware --role device`: uart, twi, pwm, adc, plant; serve: uart, i2c, plant); an unknown
// name, or one this run has no such signals for, is refused with the groups it does have.
#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "core/config_error.hpp"

namespace hilbench {

class TraceSignals {
 public:
  // `list` empty: every group `available`. `why_not`: for a group known to the bench but absent from this
  // run, why (e.g. "twi: the controller role's board has no sensor on the bus").
  TraceSignals(const std::string& list, const std::vector<std::string>& available, const std::vector<std::pair<std::string, std::string>>& why_not = {}) {
    if (list.empty()) {
      groups_.insert(available.begin(), available.end());
      return;
    }
    std::size_t begin = 0;
    while (begin <= list.size()) {
      const std::size_t comma = list.find(',', begin);
      const std::string name = list.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
      if (name.empty()) throw ConfigError("--vcd-signals: empty name in '" + list + "' (groups: " + join(available) + ")");
      if (std::find(available.begin(), available.end(), name) == available.end()) {
        for (const auto& [group, reason] : why_not) {
          if (group == name) throw ConfigError("--vcd-signals " + name + ": not in this run: " + reason + " (groups here: " + join(available) + ")");
        }
        throw ConfigError("--vcd-signals: unknown group '" + name + "' (groups here: " + join(available) + ")");
      }
      groups_.insert(name);
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
  }
  [[nodiscard]] bool has(const std::string& group) const { return groups_.count(group) != 0; }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }
  std::set<std::string> groups_;
};

}  // namespace hilbench
