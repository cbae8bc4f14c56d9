#include "input_sequence.hpp"

#include "util/csv_table.hpp"

namespace hilbench {

std::vector<std::vector<double>> read_input_sequence(const std::filesystem::path& file, const PlantModel& model) {
  const CsvTable table = read_csv(file);
  const auto specs = model.input_specs();
  std::vector<std::vector<double>> columns;
  for (const auto& spec : specs) columns.push_back(table.numeric_column(spec.name));
  std::vector<std::vector<double>> rows(table.rows.size(), std::vector<double>(specs.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < specs.size(); ++c) rows[r][c] = columns[c][r];
  }
  return rows;
}

}  // namespace hilbench
