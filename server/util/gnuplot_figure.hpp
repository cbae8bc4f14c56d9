#pragma once
// A PNG of line plots drawn by gnuplot (Debian gnuplot-nox): panels stacked in one column, each with one
// or more curves read from CSV files, horizontal reference lines and vertical markers. The one plotter of
// the project: a scenario's plot.png and `hilbench identify --plot` both describe a figure and call this.
// Writes the gnuplot script beside the PNG (kept, so a user without gnuplot can still draw it elsewhere).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace hilbench {

struct PlotCurve {
  std::filesystem::path csv;  // comma-separated, header on line 1, empty cells missing
  std::size_t x_column = 1;   // 1-based
  std::size_t y_column = 2;   // 1-based
  double scale = 1.0;         // y is drawn as scale * column
  bool wrap = false;          // y wrapped into [-pi, pi) before scaling (angles that turn over)
  std::string label;          // in the panel's key; no key when no curve of the panel has one
  std::string color = "#1f5fbf";
  double line_width = 1.5;  // a wide pale curve under a thin one keeps both visible where they agree
};

struct PlotPanel {
  std::string title;    // the y axis label
  std::string heading;  // a line above the panel (none when empty)
  std::vector<PlotCurve> curves;
  std::vector<double> lines;    // horizontal reference lines (y values)
  std::vector<double> markers;  // vertical dashed markers (x values): events, a scored window's edges
};

struct PlotFigure {
  std::filesystem::path png;
  std::filesystem::path script;  // where the gnuplot script is written (default: png with .gp)
  std::string title;
  std::string x_label = "t (s)";
  std::vector<PlotPanel> panels;
};

// Returns "" when the PNG was written, otherwise why not ("gnuplot not found (install Debian gnuplot-nox)
// ...", "gnuplot failed, see FILE.log", ...). Never throws for a missing or failing gnuplot: a plot is an
// extra, and the caller reports the note.
[[nodiscard]] std::string write_plot_png(const PlotFigure& figure);

}  // namespace hilbench
