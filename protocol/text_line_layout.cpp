#include "text_line_layout.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"


namespace hilbench {

bool is_field_name(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front())) != 0) return false;
  for (const char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') return false;
  }
  return true;
}

std::optional<TextFieldType> parse_text_field_type(std::string_view name) {
  if (name == "float") return TextFieldType::float_value;
  if (name == "int") return TextFieldType::integer;
  return std::nullopt;
}

std::string_view text_field_type_name(TextFieldType type) { return type == TextFieldType::integer ? "int" : "float"; }

std::string known_text_field_types() { return "float, int"; }

TextLineLayout::TextLineLayout(std::string name, std::vector<TextFieldSpec> fields, std::string separator,
                               std::string terminator)
    : name_(std::move(name)), fields_(std::move(fields)), separator_(std::move(separator)), terminator_(std::move(terminator)) {
  if (terminator_.empty()) throw ConfigError(name_ + ".terminator: expected a non-empty string (lines must end)");
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i].name.empty()) throw ConfigError(name_ + ".fields[" + std::to_string(i) + "]: empty field name");
    for (std::size_t j = 0; j < i; ++j) {
      if (fields_[j].name == fields_[i].name) {
        throw ConfigError(name_ + ".fields[" + std::to_string(i) + "]: duplicate field name \"" + fields_[i].name + "\"");
      }
    }
  }
}

std::optional<std::size_t> TextLineLayout::find(const std::string& field_name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i].name == field_name) return i;
  }
  return std::nullopt;
}

std::size_t TextLineLayout::index_of(const std::string& field_name) const {
  if (const auto i = find(field_name)) return *i;
  const std::string known = join(fields_, [](const auto& f) { return f.name; });
  throw ConfigError(name_ + ": no field \"" + field_name + "\" (fields: " + known + ")");
}

namespace {

TextFieldSpec parse_text_field(const nlohmann::json& entry, const std::string& where) {
  if (!entry.is_object()) {
    throw ConfigError(where + ": expected an object (name, type, decimals, unit, meaning), got " + json_type_name(entry));
  }
  reject_unknown_keys(entry, {"name", "type", "decimals", "unit", "meaning"}, where);
  TextFieldSpec spec;
  spec.name = require_string(entry, "name", where);
  if (!is_field_name(spec.name)) {
    throw ConfigError(where + ".name: expected letters, digits and '_' (not starting with a digit), got \"" + spec.name + "\"");
  }
  const std::string named = where + " (" + spec.name + ")";
  const std::string type_name = require_string(entry, "type", where);
  const auto type = parse_text_field_type(type_name);
  if (!type) {
    throw ConfigError(named + ": unknown type \"" + type_name + "\" (known: " + known_text_field_types() + ")");
  }
  spec.type = *type;
  if (entry.contains("decimals")) {
    if (spec.type != TextFieldType::float_value) throw ConfigError(named + ".decimals: only a float field has decimals");
    const auto& d = entry.at("decimals");
    if (!d.is_number_unsigned() || d.get<std::uint64_t>() > 7) {
      throw ConfigError(named + ".decimals: expected an integer in [0, 7] (a 32-bit float has ~7 digits), got " + d.dump());
    }
    spec.decimals = static_cast<int>(d.get<std::uint64_t>());
  }
  if (entry.contains("unit")) spec.unit = require_string(entry, "unit", where);
  if (entry.contains("meaning")) spec.meaning = require_string(entry, "meaning", where);
  return spec;
}

}  // namespace

TextLineLayout parse_text_line_layout(const nlohmann::json& object, const std::string& where, const std::string& layout_name) {
  reject_unknown_keys(object, {"format", "separator", "terminator", "fields"}, where);
  const std::string separator = require_string(object, "separator", where);
  const std::string terminator = require_string(object, "terminator", where);
  if (terminator.empty()) throw ConfigError(where + ".terminator: expected a non-empty string (lines must end)");
  const nlohmann::json& list = require_key(object, "fields", where);
  if (!list.is_array()) throw ConfigError(where + ".fields: expected an array, got " + json_type_name(list));
  if (list.empty()) throw ConfigError(where + ".fields: expected at least one field");
  std::vector<TextFieldSpec> fields;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string fw = where + ".fields[" + std::to_string(i) + "]";
    TextFieldSpec spec = parse_text_field(list[i], fw);
    for (std::size_t j = 0; j < fields.size(); ++j) {
      if (fields[j].name == spec.name) {
        throw ConfigError(fw + ": duplicate field name \"" + spec.name + "\" (also fields[" + std::to_string(j) + "])");
      }
    }
    fields.push_back(std::move(spec));
  }
  // A separator that could appear inside a printed number would make lines unparseable.
  for (const char c : separator) {
    if (std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '-') {
      throw ConfigError(where + ".separator: must not contain digits, '.' or '-' (they appear in printed numbers)");
    }
  }
  return TextLineLayout(layout_name, std::move(fields), separator, terminator);
}

std::string arduino_print_float(double value, int decimals) {
  float number = static_cast<float>(value);
  if (std::isnan(number)) return "nan";
  if (std::isinf(number)) return "inf";
  if (number > 4294967040.0f || number < -4294967040.0f) return "ovf";
  std::string out;
  if (number < 0.0f) {
    out += '-';
    number = -number;
  }
  float rounding = 0.5f;
  for (int i = 0; i < decimals; ++i) rounding /= 10.0f;
  number += rounding;
  const auto int_part = static_cast<std::uint32_t>(number);
  float remainder = number - static_cast<float>(int_part);
  out += std::to_string(int_part);
  if (decimals > 0) out += '.';
  for (int i = 0; i < decimals; ++i) {
    remainder *= 10.0f;
    const auto digit = static_cast<unsigned>(remainder);
    out += static_cast<char>('0' + (digit % 10));
    remainder -= static_cast<float>(digit);
  }
  return out;
}

std::string arduino_print_long(double value) {
  if (!std::isfinite(value)) return "0";
  const double t = std::trunc(value);
  const auto wrapped = static_cast<std::int32_t>(static_cast<std::uint32_t>(
      static_cast<std::int64_t>(std::fmod(t, 4294967296.0))));
  return std::to_string(wrapped);
}

TextLine::TextLine(TextLineLayout layout) : layout_(std::move(layout)), values_(layout_.fields().size(), 0.0) {}

void TextLine::set_number(std::size_t field, double value) { values_.at(field) = value; }

std::string TextLine::encode() const {
  std::string out;
  for (std::size_t i = 0; i < values_.size(); ++i) {
    if (i > 0) out += layout_.separator();
    const TextFieldSpec& f = layout_.fields()[i];
    out += f.type == TextFieldType::integer ? arduino_print_long(values_[i]) : arduino_print_float(values_[i], f.decimals);
  }
  return out + layout_.terminator();
}

void TextLine::parse(std::string_view line) {
  const std::string& term = layout_.terminator();
  if (line.size() >= term.size() && line.substr(line.size() - term.size()) == term) line.remove_suffix(term.size());
  const std::string& sep = layout_.separator();
  // Parsed aside and kept only when the whole line parses: a host keeps the last good line's values.
  std::vector<double> values(values_.size());
  std::size_t pos = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& name = layout_.fields()[i].name;
    if (pos > line.size()) throw std::invalid_argument(layout_.name() + ": line ends before field \"" + name + "\"");
    std::size_t end = sep.empty() ? line.size() : line.find(sep, pos);
    if (end == std::string_view::npos || i + 1 == values.size()) end = line.size();
    const std::string text(line.substr(pos, end - pos));
    char* stop = nullptr;
    const double v = std::strtod(text.c_str(), &stop);
    if (text.empty() || stop != text.c_str() + text.size()) {
      throw std::invalid_argument(layout_.name() + ": field \"" + name + "\" is not a number: \"" + text + "\"");
    }
    values[i] = v;
    pos = end + sep.size();
  }
  values_ = std::move(values);
}

}  // namespace hilbench
