#include "core/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "core/config_error.hpp"
#include "core/text.hpp"

namespace hilbench {

namespace {
// nlohmann reports a byte offset; users want line:column.
std::string line_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < text.size() && i + 1 < byte; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..." -> "syntax error ...",
// "[json.exception.out_of_range.406] number overflow parsing '1e999'" -> "number overflow parsing '1e999'".
std::string json_error_reason(const nlohmann::json::exception& e) {
  std::string what = e.what();
  if (const auto id_end = what.find("] "); id_end != std::string::npos) what.erase(0, id_end + 2);
  if (const auto colon = what.find(": "); colon != std::string::npos && what.starts_with("parse error")) what.erase(0, colon + 2);
  return what;
}

template <typename Allowed>
void reject_unknown(const nlohmann::json& object, const Allowed& allowed, const std::string& where) {
  if (!object.is_object()) return;
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const auto& k : allowed) known = known || std::string_view(k) == key;
    if (!known) {
      std::vector<std::string> sorted(allowed.begin(), allowed.end());
      std::sort(sorted.begin(), sorted.end());
      throw ConfigError(key_path(where, key) + ": unknown key (allowed: " + join(sorted) + ")");
    }
  }
}
}  // namespace

std::string key_path(const std::string& where, const std::string& key) {
  if (where.empty()) return key;
  return where.back() == ':' ? where + " " + key : where + "." + key;
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot open file");
  // A directory opens, and reading it throws std::ios_base::failure ("basic_filebuf::underflow ...").
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path.string() + ": is a directory, not a JSON file");
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure& e) {
    throw ConfigError(path.string() + ": cannot read file (" + e.what() + ")");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(path.string() + ":" + line_column(text, e.byte) + ": invalid JSON: " + json_error_reason(e));
  } catch (const nlohmann::json::out_of_range& e) {  // a number beyond a double's range
    throw ConfigError(path.string() + ": invalid JSON: " + json_error_reason(e));
  }
}

nlohmann::json parse_json_text(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError("malformed JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    throw ConfigError(std::string("malformed JSON: ") + e.what());
  }
}

std::string json_type_name(const nlohmann::json& value) {
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

void reject_unknown_keys(const nlohmann::json& object, std::initializer_list<std::string_view> allowed, const std::string& where) {
  reject_unknown(object, allowed, where);
}
void reject_unknown_keys(const nlohmann::json& object, const std::set<std::string>& allowed, const std::string& where) {
  reject_unknown(object, allowed, where);
}
void reject_unknown_keys(const nlohmann::json& object, const std::vector<std::string>& allowed, const std::string& where) {
  reject_unknown(object, allowed, where);
}

const nlohmann::json& require_object(const nlohmann::json& value, const std::string& where) {
  if (!value.is_object()) throw ConfigError(where + ": expected an object, got " + json_type_name(value));
  return value;
}

double require_number(const nlohmann::json& value, const std::string& where) {
  if (!value.is_number()) throw ConfigError(where + ": expected a number, got " + json_type_name(value));
  return value.get<double>();
}

double require_finite(const nlohmann::json& value, const std::string& where) {
  const double v = require_number(value, where);
  if (!std::isfinite(v)) throw ConfigError(where + ": expected a finite number");
  return v;
}

double require_number_in(const nlohmann::json& value, double min, double max, const std::string& where) {
  const double v = require_number(value, where);
  if (!(v >= min && v <= max)) {
    throw ConfigError(where + ": expected a number in [" + format_number(min) + ", " + format_number(max) + "], got " + value.dump());
  }
  return v;
}

std::string require_string_value(const nlohmann::json& value, const std::string& where) {
  if (!value.is_string()) throw ConfigError(where + ": expected a string, got " + json_type_name(value));
  return value.get<std::string>();
}

bool require_boolean(const nlohmann::json& value, const std::string& where) {
  if (!value.is_boolean()) throw ConfigError(where + ": expected true or false, got " + json_type_name(value));
  return value.get<bool>();
}

const nlohmann::json& require_key(const nlohmann::json& object, const std::string& key, const std::string& where) {
  if (!object.is_object()) throw ConfigError(where + ": expected an object, got " + json_type_name(object));
  const auto it = object.find(key);
  if (it == object.end()) throw ConfigError(key_path(where, key) + ": missing key");
  return *it;
}

std::string require_string(const nlohmann::json& object, const std::string& key, const std::string& where) {
  return require_string_value(require_key(object, key, where), key_path(where, key));
}

const nlohmann::json& require_object_key(const nlohmann::json& object, const std::string& key, const std::string& where) {
  return require_object(require_key(object, key, where), key_path(where, key));
}

double number_or(const nlohmann::json& object, const std::string& key, double fallback, double min, double max,
                 const std::string& where) {
  if (!object.is_object() || !object.contains(key)) return fallback;
  return require_number_in(object.at(key), min, max, key_path(where, key));
}

double finite_or(const nlohmann::json& object, const std::string& key, double fallback, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) return fallback;
  return require_finite(object.at(key), key_path(where, key));
}

std::string string_or(const nlohmann::json& object, const std::string& key, const std::string& fallback, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) return fallback;
  return require_string_value(object.at(key), key_path(where, key));
}

bool boolean_or(const nlohmann::json& object, const std::string& key, bool fallback, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) return fallback;
  return require_boolean(object.at(key), key_path(where, key));
}

std::vector<double> require_numbers(const nlohmann::json& value, std::size_t count, const std::string& where) {
  if (!value.is_array() || (count != 0 && value.size() != count)) {
    throw ConfigError(where + ": expected an array of " + (count != 0 ? std::to_string(count) + " " : "") + "numbers, got " +
                      json_type_name(value) + (value.is_array() ? " of " + std::to_string(value.size()) : ""));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(require_finite(value[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<std::string> require_strings(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array() || value.empty()) throw ConfigError(where + ": expected a non-empty array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(require_string_value(value[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace hilbench
