#include "fit_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "util/gnuplot_figure.hpp"

namespace hilbench {

namespace {

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

std::string percent(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f %%", v);
  return std::isfinite(v) ? std::string(buffer) : std::string("n/a");
}

}  // namespace

std::string write_fit_plot(const std::filesystem::path& png, const std::string& title, const std::vector<PlottedExperiment>& runs) {
  const std::filesystem::path data = std::filesystem::path(png).replace_extension(".plot.csv");
  PlotFigure figure;
  figure.png = png;
  figure.script = std::filesystem::path(png).replace_extension(".plot.gp");
  figure.title = title;
  // One CSV for every curve: per experiment a time column, then measured and simulated per channel; a
  // shorter experiment leaves its cells empty (gnuplot's missing value).
  std::vector<std::string> header;
  std::size_t rows = 0;
  for (const auto& run : runs) {
    const IdentExperiment& e = *run.experiment;
    const std::size_t time_column = header.size() + 1;
    header.push_back(run.role + "_t_s");
    const double t0 = e.sample_s.front();
    std::vector<double> markers;
    if (e.score_begin > 0) markers.push_back(e.sample_s[e.score_begin] - t0);
    if (e.score_end < e.samples()) markers.push_back(e.sample_s[e.score_end] - t0);
    for (std::size_t c = 0; c < e.channels.size(); ++c) {
      const MeasuredChannel& ch = e.channels[c];
      PlotCurve measured;
      measured.csv = data;
      measured.x_column = time_column;
      measured.y_column = header.size() + 1;
      measured.label = "measured " + ch.column;
      measured.color = "#8fb3e8";
      measured.line_width = 4.0;
      header.push_back(run.role + "_measured_" + ch.signal);
      PlotCurve simulated = measured;
      simulated.y_column = header.size() + 1;
      simulated.label = "simulated " + ch.signal;
      simulated.color = "#c0392b";
      simulated.line_width = 1.2;
      header.push_back(run.role + "_simulated_" + ch.signal);
      const double fit = c < run.fit_percent.size() ? run.fit_percent[c] : NAN;
      figure.panels.push_back(PlotPanel{ch.signal, run.role + ": " + std::filesystem::path(e.source).filename().string() + " " + ch.signal + ", " + percent(fit) + " fit",
                                        {measured, simulated}, {}, markers});
    }
    rows = std::max(rows, e.score_end);
  }
  {
    std::ofstream out(data);
    for (std::size_t i = 0; i < header.size(); ++i) out << (i > 0 ? "," : "") << header[i];
    out << "\n";
    for (std::size_t k = 0; k < rows; ++k) {
      bool first = true;
      for (const auto& run : runs) {
        const IdentExperiment& e = *run.experiment;
        const bool has = k < e.score_end;
        out << (first ? "" : ",") << (has ? cell(e.sample_s[k] - e.sample_s.front()) : "");
        first = false;
        for (std::size_t c = 0; c < e.channels.size(); ++c) {
          out << "," << (has ? cell(e.channels[c].values[k]) : "") << "," << (has && k < run.simulated[c].size() ? cell(run.simulated[c][k]) : "");
        }
      }
      out << "\n";
    }
    if (!out) return "cannot write " + data.string();
  }
  return write_plot_png(figure);
}

}  // namespace hilbench
