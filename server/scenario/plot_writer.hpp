#pragma once
// plot.png: one panel per asserted (and "plot"-listed) signal over time, with the assertion windows'
// reference lines and a vertical marker at every event, drawn from trace.csv by the project's gnuplot
// figure writer (util/gnuplot_figure.hpp). Returns "" when written, otherwise why not (gnuplot missing,
// ...); a missing plot never fails a run.
#include <filesystem>
#include <string>
#include <vector>

namespace hilbench::scenario {

struct TracePanel {
  std::string title;        // the signal name (and unit)
  std::size_t csv_column;   // 1-based column in trace.csv
  double scale = 1.0;
  bool wrap = false;
  std::vector<double> lines;  // horizontal reference lines
};

[[nodiscard]] std::string write_plot(const std::filesystem::path& dir, const std::string& title, const std::vector<TracePanel>& panels,
                                     const std::vector<double>& event_times);

}  // namespace hilbench::scenario
