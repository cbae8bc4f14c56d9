#pragma once
// A text telemetry line declared as data, the text counterpart of PacketLayout: which values a line
// holds, in which order, how each is printed (Arduino Print semantics), the separator between them and
// the terminator (println's CR LF). A firmware fills a TextLine by field and encodes it; a host parses
// one back. Bytes and formatting only; the values' meaning is the firmware's.
//
// In a protocol file:  "telemetry": {"format": "text", "separator": "\t", "terminator": "\r\n",
//                                    "fields": [{"name": "angle_rad", "type": "float", "decimals": 2}, ...]}
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace hilbench {

// A field name is an identifier (letters, digits and '_', not starting with a digit), so that a host can
// use it as a struct field or variable name; both packet and text layouts require it.
[[nodiscard]] bool is_field_name(const std::string& name);

// How a value is printed: Serial.print(float, decimals) or Serial.print(long).
enum class TextFieldType { float_value, integer };

[[nodiscard]] std::optional<TextFieldType> parse_text_field_type(std::string_view name);
[[nodiscard]] std::string_view text_field_type_name(TextFieldType type);
[[nodiscard]] std::string known_text_field_types();  // "float, int", for messages

struct TextFieldSpec {
  std::string name;
  TextFieldType type = TextFieldType::float_value;
  int decimals = 2;  // float only: Serial.print(x) prints 2
  std::string unit;
  std::string meaning;
};

class TextLineLayout {
 public:
  TextLineLayout() = default;
  // Throws ConfigError on an empty or duplicate field name or an empty terminator.
  TextLineLayout(std::string name, std::vector<TextFieldSpec> fields, std::string separator, std::string terminator);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::vector<TextFieldSpec>& fields() const { return fields_; }
  [[nodiscard]] const std::string& separator() const { return separator_; }
  [[nodiscard]] const std::string& terminator() const { return terminator_; }
  [[nodiscard]] std::optional<std::size_t> find(const std::string& field_name) const;
  [[nodiscard]] std::size_t index_of(const std::string& field_name) const;  // ConfigError listing the fields

 private:
  std::string name_;
  std::vector<TextFieldSpec> fields_;
  std::string separator_ = "\t";
  std::string terminator_ = "\r\n";
};

// Parses the JSON object of a text layout; every problem is a ConfigError "where.fields[i] (name): ...".
[[nodiscard]] TextLineLayout parse_text_line_layout(const nlohmann::json& object, const std::string& where,
                                                    const std::string& layout_name);

// Arduino's Print::printFloat on an AVR, where double is a 32-bit float: "nan", "inf", "ovf" beyond
// ±4294967040, round half up at the last decimal by adding 0.5·10^-d, then digits by repeated ×10 (so
// -0.001 prints "-0.00", as on the board).
[[nodiscard]] std::string arduino_print_float(double value, int decimals);
// Print::print(long): decimal, a 32-bit value (wraps as the cast to long does).
[[nodiscard]] std::string arduino_print_long(double value);

// One line's values, encoded by the layout.
class TextLine {
 public:
  explicit TextLine(TextLineLayout layout);
  [[nodiscard]] const TextLineLayout& layout() const { return layout_; }
  void set_number(std::size_t field, double value);  // std::out_of_range on a bad index
  void set(const std::string& field_name, double value) { set_number(layout_.index_of(field_name), value); }
  [[nodiscard]] double get_number(std::size_t field) const { return values_.at(field); }
  // The bytes the firmware prints: fields joined by the separator, then the terminator.
  [[nodiscard]] std::string encode() const;
  // A host's view: parse one line (with or without its terminator) back into values. Throws
  // std::invalid_argument naming the field that is missing or not a number, and then changes nothing.
  void parse(std::string_view line);

 private:
  TextLineLayout layout_;
  std::vector<double> values_;
};

}  // namespace hilbench
