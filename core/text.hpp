#pragma once
// Small text helpers every layer uses in its messages and output: lists of names, hex dumps, numbers
// written so that they read back exactly, and numbers read strictly.
#include <concepts>
#include <cstdint>
#include <iterator>
#include <utility>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hilbench {

// "a, b, c": the names of a range (anything iterable whose elements convert to std::string_view, or
// through `name` from each element), for "unknown X (known: ...)" messages.
template <typename Range>
[[nodiscard]] std::string join(const Range& items, std::string_view separator = ", ") {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += separator;
    out += std::string_view(item);
  }
  return out;
}
template <typename Range, typename Name>
  requires std::invocable<Name, decltype(*std::begin(std::declval<const Range&>()))>
[[nodiscard]] std::string join(const Range& items, Name name, std::string_view separator = ", ") {
  std::string out;
  bool first = true;
  for (const auto& item : items) {
    if (!first) out += separator;
    first = false;
    out += std::string_view(name(item));
  }
  return out;
}

// Lower-case hex, two digits per byte, no separators ("00ff10").
[[nodiscard]] std::string hex(std::span<const std::uint8_t> bytes);

// The shortest text that parses back to exactly `value` ("0.1", "546.3", "1e-07"); "nan" for NaN.
[[nodiscard]] std::string format_number(double value);

// Strict number parsing for option values and CSV cells: the whole text (surrounding blanks and one
// leading '+' allowed) must be a finite number.
[[nodiscard]] std::optional<double> parse_finite_double(const std::string& text);

}  // namespace hilbench
