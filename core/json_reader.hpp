#pragma once
// The one typed reader for every JSON input (plant, protocol, device, scenario and lab files, control
// requests): each accessor checks the type or range and throws ConfigError naming where it looked —
// "FILE: key.path: expected a number in [0, 1], got 3" — so a bad file never crashes and its message
// names the file, the key and what was expected.
//
// `where` is the path of the value itself: "FILE:" for a file's top level, "FILE: firmware.timing"
// below it. key_path() appends a key: "FILE: firmware", "FILE: firmware.timing.i2c_read_us".
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hilbench {

// The path of `key` inside the value at `where` (see above).
[[nodiscard]] std::string key_path(const std::string& where, const std::string& key);

// Parses a JSON file; a syntax error names the file, line and column.
[[nodiscard]] nlohmann::json read_json_file(const std::filesystem::path& path);
// Parses JSON text that is not a file (a control request line, a dashboard message, a record's header or
// journal line): ConfigError "malformed JSON at byte N: ..." when it is not JSON, a number beyond a
// double's range (1e999) included, which nlohmann reports as out_of_range rather than as a parse error.
[[nodiscard]] nlohmann::json parse_json_text(const std::string& text);

// "a number", "an object", ... for "expected X, got Y" messages.
[[nodiscard]] std::string json_type_name(const nlohmann::json& value);

// Throws ConfigError naming `where.key` for any key of `object` not in `allowed` ("unknown key
// (allowed: a, b, c)", sorted).
void reject_unknown_keys(const nlohmann::json& object, std::initializer_list<std::string_view> allowed, const std::string& where);
void reject_unknown_keys(const nlohmann::json& object, const std::set<std::string>& allowed, const std::string& where);
void reject_unknown_keys(const nlohmann::json& object, const std::vector<std::string>& allowed, const std::string& where);

// The value itself, typed.
const nlohmann::json& require_object(const nlohmann::json& value, const std::string& where);
[[nodiscard]] double require_number(const nlohmann::json& value, const std::string& where);
[[nodiscard]] double require_finite(const nlohmann::json& value, const std::string& where);
[[nodiscard]] double require_number_in(const nlohmann::json& value, double min, double max, const std::string& where);
[[nodiscard]] std::string require_string_value(const nlohmann::json& value, const std::string& where);
[[nodiscard]] bool require_boolean(const nlohmann::json& value, const std::string& where);

// A key of an object, typed ("where.key: missing key" when absent).
[[nodiscard]] const nlohmann::json& require_key(const nlohmann::json& object, const std::string& key, const std::string& where);
[[nodiscard]] std::string require_string(const nlohmann::json& object, const std::string& key, const std::string& where);
[[nodiscard]] const nlohmann::json& require_object_key(const nlohmann::json& object, const std::string& key, const std::string& where);

// An optional key of an object: `fallback` when absent (or when `object` is not an object), else checked.
[[nodiscard]] double number_or(const nlohmann::json& object, const std::string& key, double fallback, double min, double max,
                               const std::string& where);
[[nodiscard]] double finite_or(const nlohmann::json& object, const std::string& key, double fallback, const std::string& where);
[[nodiscard]] std::string string_or(const nlohmann::json& object, const std::string& key, const std::string& fallback,
                                    const std::string& where);
[[nodiscard]] bool boolean_or(const nlohmann::json& object, const std::string& key, bool fallback, const std::string& where);
// An array of exactly `count` finite numbers (any length when count is 0).
[[nodiscard]] std::vector<double> require_numbers(const nlohmann::json& value, std::size_t count, const std::string& where);
// A non-empty array of strings.
[[nodiscard]] std::vector<std::string> require_strings(const nlohmann::json& value, const std::string& where);

}  // namespace hilbench
