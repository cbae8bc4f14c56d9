#include "plot_writer.hpp"

#include "util/gnuplot_figure.hpp"

namespace hilbench::scenario {

std::string write_plot(const std::filesystem::path& dir, const std::string& title, const std::vector<TracePanel>& panels,
                       const std::vector<double>& event_times) {
  PlotFigure figure;
  figure.png = dir / "plot.png";
  figure.script = dir / "plot.gp";
  figure.title = title;
  for (const TracePanel& p : panels) {
    PlotCurve curve;
    curve.csv = dir / "trace.csv";
    curve.y_column = p.csv_column;
    curve.scale = p.scale;
    curve.wrap = p.wrap;
    figure.panels.push_back(PlotPanel{p.title, {}, {curve}, p.lines, event_times});
  }
  return write_plot_png(figure);
}

}  // namespace hilbench::scenario
