#include "csv_table.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/config_error.hpp"
#include "core/text.hpp"

namespace hilbench {

namespace {
std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  for (auto& s : cells) {  // trim surrounding blanks so "t, u" reads as "u"
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return cells;
}
}  // namespace

CsvTable parse_csv(const std::string& text, const std::string& source) {
  CsvTable table;
  table.source = source;
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line.front() == '#') {
      if (line.back() == '\r') line.pop_back();
      table.comments.emplace_back(number, std::move(line));
      continue;
    }
    auto cells = split_line(line);
    if (!have_header) {
      table.header = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != table.header.size()) {
      throw ConfigError(source + ":" + std::to_string(number) + ": expected " + std::to_string(table.header.size()) +
                        " columns as in the header, got " + std::to_string(cells.size()));
    }
    table.rows.push_back(std::move(cells));
    table.line_numbers.push_back(number);
  }
  if (!have_header) throw ConfigError(source + ": empty file (expected a header line)");
  return table;
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot open file");
  // A directory opens, and reading it throws std::ios_base::failure ("basic_filebuf::underflow ...").
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path.string() + ": is a directory, not a CSV file");
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure& e) {
    throw ConfigError(path.string() + ": cannot read file (" + e.what() + ")");
  }
  return parse_csv(text, path.string());
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  const std::string have = join(header);
  throw ConfigError(source + ":1: missing column '" + name + "' (header has: " + have + ")");
}

std::vector<double> CsvTable::numeric_column(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto value = parse_finite_double(rows[r][c]);
    if (!value) {
      throw ConfigError(source + ":" + std::to_string(line_numbers[r]) + ": column '" + name + "': '" + rows[r][c] +
                        "' is not a finite number");
    }
    out.push_back(*value);
  }
  return out;
}

void CsvWriter::header(const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) out_ << (i ? "," : "") << names[i];
  out_ << '\n';
}

void CsvWriter::row(const std::vector<double>& values) {
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) line += ',';
    line += format_number(values[i]);
  }
  line += '\n';
  out_ << line;
}

}  // namespace hilbench
