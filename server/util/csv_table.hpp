#pragma once
// CSV input with errors that name the file, the line and the column; CSV output with shortest
// round-trip number formatting (so identical runs give identical bytes).
#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace hilbench {

struct CsvTable {
  std::string source;                        // file name used in messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> line_numbers;     // 1-based file line of each row
  // Lines starting with '#' (a packet record's header and journal), with their line numbers, in order.
  std::vector<std::pair<std::size_t, std::string>> comments;

  [[nodiscard]] std::size_t column(const std::string& name) const;  // ConfigError if absent
  // Every cell of the column as a finite number; ConfigError "file:LINE: column 'c': 'x' is not a number".
  [[nodiscard]] std::vector<double> numeric_column(const std::string& name) const;
};

// Reads a comma-separated file with a header line. Blank lines are skipped, '#' lines kept aside in
// `comments`; CRLF is accepted.
[[nodiscard]] CsvTable read_csv(const std::filesystem::path& path);
[[nodiscard]] CsvTable parse_csv(const std::string& text, const std::string& source);

class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {}
  void header(const std::vector<std::string>& names);
  void row(const std::vector<double>& values);

 private:
  std::ostream& out_;
};

}  // namespace hilbench
