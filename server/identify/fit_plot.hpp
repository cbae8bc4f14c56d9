#pragma once
// `hilbench identify --plot FILE.png`: the measured and the simulated outputs of every experiment (the fit
// data, then the --validate data) over time, one panel per measured channel, titled with its NRMSE fit and
// with the scored window's edges marked. Drawn by the project's gnuplot figure writer; the curves go to
// FILE.plot.csv and the script to FILE.plot.gp beside the PNG.
#include <filesystem>
#include <string>
#include <vector>

#include "ident_experiment.hpp"

namespace hilbench {

struct PlottedExperiment {
  std::string role;  // "fit" or "validate"
  const IdentExperiment* experiment = nullptr;
  std::vector<std::vector<double>> simulated;  // [channel][sample], samples 0 .. score_end
  std::vector<double> fit_percent;             // per channel, over the scored window
};

// Returns "" when the PNG was written, else why not (as write_plot_png; also a data file it cannot write).
[[nodiscard]] std::string write_fit_plot(const std::filesystem::path& png, const std::string& title, const std::vector<PlottedExperiment>& runs);

}  // namespace hilbench
