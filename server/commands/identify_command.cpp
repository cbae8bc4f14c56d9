// hilbench identify: fits a plant's parameters to recorded experiments by output error, and writes the
// result as a preset that `serve --plant` and scenarios take directly: the twin of one physical unit.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "device/device_spec.hpp"
#include "identify/fit_plot.hpp"
#include "identify/output_error_fit.hpp"
#include "identify/record_experiment.hpp"
#include "util/fit_metrics.hpp"

namespace hilbench {
namespace {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double parse_number(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) throw ConfigError(where + ": '" + text + "' is not a number");
  return v;
}

// "NAME=VALUE" of --start, "NAME=LO:HI" of --bounds.
std::pair<std::string, std::string> split_assignment(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError(option + " " + text + ": expected NAME=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::size_t parameter_index(const PlantModel& model, const std::string& name, const std::string& option) {
  const auto specs = model.parameter_specs();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].name == name) return i;
  }
  throw ConfigError(option + ": the model " + model.model_name() + " has no parameter '" + name + "' (parameters: " +
                    join(specs, [](const ParameterSpec& s) { return s.name; }) + ")");
}

// "FILE" or "FILE@FROM:TO" (seconds from the record's first sample; either side may be empty).
IdentExperiment load_experiment(const std::string& spec, const DeviceSpec& device, const std::vector<ChannelRequest>& channels, double dt) {
  std::string file = spec;
  double from = -INFINITY, to = INFINITY;
  if (const auto at = spec.rfind('@'); at != std::string::npos && spec.find(':', at) != std::string::npos) {
    file = spec.substr(0, at);
    const std::string window = spec.substr(at + 1);
    const auto colon = window.find(':');
    if (colon > 0) from = parse_number(window.substr(0, colon), spec);
    if (colon + 1 < window.size()) to = parse_number(window.substr(colon + 1), spec);
  }
  if (!std::filesystem::exists(file)) throw ConfigError(file + ": no such file");
  IdentExperiment e = is_packet_record(file) ? read_record_experiment(file, device, channels)
                                             : read_csv_experiment(file, *device.plant.model, dt, channels);
  if (std::isfinite(from) || std::isfinite(to)) set_score_window(e, from, to, spec);
  e.source = spec;
  return e;
}

std::vector<double> window(const std::vector<double>& v, const IdentExperiment& e) {
  return {v.begin() + static_cast<long>(e.score_begin), v.begin() + static_cast<long>(e.score_end)};
}

// NRMSE fit of every experiment's channels at `values`, as JSON [{file, samples, fit_percent: {channel: %}}];
// the simulated runs are kept in `plotted` for --plot.
nlohmann::json fits(OutputErrorProblem& problem, const std::vector<double>& values, const std::string& role, double& mean_fit,
                    std::vector<PlottedExperiment>& plotted) {
  auto simulated = problem.simulate(values);
  nlohmann::json out = nlohmann::json::array();
  double sum = 0.0;
  int count = 0;
  for (std::size_t e = 0; e < problem.experiments().size(); ++e) {
    const IdentExperiment& x = problem.experiments()[e];
    nlohmann::json per_channel = nlohmann::json::object();
    std::vector<double> channel_fits;
    for (std::size_t c = 0; c < x.channels.size(); ++c) {
      const double fit = nrmse_fit_percent(window(x.channels[c].values, x), window(simulated[e][c], x));
      per_channel[x.channels[c].column + "=" + x.channels[c].signal] = fit;
      channel_fits.push_back(fit);
      sum += fit;
      ++count;
    }
    out.push_back({{"file", x.source}, {"kind", x.kind}, {"samples", x.scored()}, {"fit_percent", per_channel}});
    plotted.push_back({role, &x, std::move(simulated[e]), std::move(channel_fits)});
  }
  mean_fit = count > 0 ? sum / count : NAN;
  return out;
}

bool input_is_constant(const std::vector<IdentExperiment>& experiments) {
  for (const auto& e : experiments) {
    for (std::size_t k = 1; k < e.score_end; ++k) {
      if (e.inputs[k] != e.inputs.front()) return false;
    }
  }
  return true;
}

int run_identify(const cli::ParsedOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  DeviceSpec device = load_device_spec(options.get("plant"));
  PlantModel& model = *device.plant.model;
  std::vector<ChannelRequest> channels;
  for (const auto& text : options.all("measured")) channels.push_back(parse_channel_request(text));
  const double dt = options.get_double("dt");

  // Which parameters, their starts and bounds.
  std::vector<std::string> names;
  if (options.has("params")) {
    names = split_commas(options.get("params"));
  } else {
    for (const auto& spec : model.parameter_specs()) {
      if (spec.identifiable) names.emplace_back(spec.name);
    }
  }
  if (names.empty()) throw ConfigError("--params: no parameter to fit (the model " + model.model_name() + " marks none identifiable; name them)");
  std::vector<BoundedParameter> params;
  for (const auto& name : names) {
    const std::size_t index = parameter_index(model, name, "--params " + name);
    const ParameterSpec& spec = model.parameter_specs()[index];
    if (std::any_of(params.begin(), params.end(), [&](const auto& p) { return p.name == name; })) throw ConfigError("--params: '" + name + "' given twice");
    params.push_back({.name = name, .index = index, .lo = spec.min, .hi = spec.max, .start = model.parameters()[index], .scale = 1.0});
  }
  const auto find_param = [&](const std::string& name, const std::string& option) -> BoundedParameter& {
    (void)parameter_index(model, name, option);  // an unknown name is named as such
    for (auto& p : params) {
      if (p.name == name) return p;
    }
    throw ConfigError(option + ": '" + name + "' is not among the fitted parameters (" + join(names) + ")");
  };
  for (const auto& text : options.all("start")) {
    const auto [name, value] = split_assignment(text, "--start");
    find_param(name, "--start " + text).start = parse_number(value, "--start " + text);
  }
  for (const auto& text : options.all("bounds")) {
    const auto [name, range] = split_assignment(text, "--bounds");
    BoundedParameter& p = find_param(name, "--bounds " + text);
    const auto colon = range.find(':');
    if (colon == std::string::npos) throw ConfigError("--bounds " + text + ": expected NAME=LO:HI");
    const double lo = parse_number(range.substr(0, colon), "--bounds " + text);
    const double hi = parse_number(range.substr(colon + 1), "--bounds " + text);
    const ParameterSpec& spec = model.parameter_specs()[p.index];
    if (!(lo < hi) || lo < spec.min || hi > spec.max) {
      throw ConfigError("--bounds " + text + ": must be LO < HI within the schema's " + describe_range(spec) + " for " + name);
    }
    p.lo = lo;
    p.hi = hi;
  }
  nlohmann::json notes = nlohmann::json::array();
  for (auto& p : params) {
    const std::string source = options.has("start") ? "the start" : "the preset's value";
    if (!(p.start >= p.lo && p.start <= p.hi)) {
      throw ConfigError("identify: the bounds of " + p.name + " [" + format_number(p.lo) + ", " + format_number(p.hi) + "] exclude its start " +
                        format_number(p.start) + " (" + source + "; give --start " + p.name + "=VALUE inside them)");
    }
    p.scale = p.start != 0.0 ? std::abs(p.start) : 1.0;
    if (p.start == p.lo || p.start == p.hi) {
      // On a bound the optimiser's coordinate is infinite: start just inside.
      const double width = std::isfinite(p.hi - p.lo) ? p.hi - p.lo : 1.0;
      p.start = p.start == p.lo ? p.lo + 1e-3 * width : p.hi - 1e-3 * width;
      notes.push_back(p.name + " started on its bound; moved inside to " + format_number(p.start));
    }
    model.parameters().set(p.name, p.start);
  }
  model.parameters_changed();

  std::vector<IdentExperiment> data, held_out;
  for (const auto& spec : options.all("data")) data.push_back(load_experiment(spec, device, channels, dt));
  for (const auto& spec : options.all("validate")) held_out.push_back(load_experiment(spec, device, channels, dt));
  if (data.empty()) throw cli::UsageError("hilbench identify: --data FILE is required");
  std::size_t samples = 0;
  for (const auto& e : data) samples += e.scored();
  const std::size_t needed = std::max<std::size_t>(20, 10 * params.size());
  if (samples < needed) {
    throw ConfigError(data.front().source + ": " + std::to_string(samples) + " samples; identify needs at least " + std::to_string(needed) +
                      " to fit " + std::to_string(params.size()) + " parameters");
  }

  std::vector<std::size_t> indices;
  for (const auto& p : params) indices.push_back(p.index);
  OutputErrorProblem problem(device.plant, data, indices);
  const std::string gradient = options.get("gradient");
  if (gradient == "central-difference") {
    problem.drop_sensitivities("--gradient central-difference");
  } else if (gradient == "sensitivity" && !problem.has_sensitivities()) {
    throw ConfigError("--gradient sensitivity: " + problem.sensitivity_note());
  } else if (gradient != "auto" && gradient != "sensitivity") {
    throw cli::UsageError("hilbench identify: --gradient " + gradient + ": expected auto, sensitivity or central-difference");
  }
  std::vector<double> starts;
  for (const auto& p : params) starts.push_back(p.start);
  if (const auto lost = unidentifiable_parameters(problem, params, starts); !lost.empty()) {
    std::string why = input_is_constant(data) ? " (the input is constant: it does not excite the dynamics these parameters shape)" : "";
    throw ConfigError("identify: not identifiable from " + data.front().source + (data.size() > 1 ? " and the rest" : "") + ": " + join(lost) +
                      why + "; fix them (leave them out of --params) or record a richer input");
  }

  FitSettings settings;
  settings.starts = static_cast<int>(options.get_integer("starts"));
  settings.seed = static_cast<std::uint64_t>(options.get_integer("seed"));
  settings.max_iterations = static_cast<int>(options.get_integer("max-iterations"));
  if (settings.starts < 1 || settings.max_iterations < 1) throw cli::UsageError("hilbench identify: --starts and --max-iterations must be >= 1");
  const FitResult result = fit_output_error(problem, params, settings);

  nlohmann::json report;
  report["plant"] = device.plant.name;
  report["model"] = model.model_name();
  nlohmann::json fitted = nlohmann::json::array();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const ParameterSpec& spec = model.parameter_specs()[params[i].index];
    fitted.push_back({{"name", params[i].name}, {"unit", spec.unit}, {"value", result.value[i]}, {"std_error", number_or_null(result.std_error[i])},
                      {"start", params[i].start}, {"bounds", {number_or_null(params[i].lo), number_or_null(params[i].hi)}}});
  }
  report["params"] = fitted;
  nlohmann::json matrix = nlohmann::json::array();
  for (const auto& row : result.correlation) {
    nlohmann::json r = nlohmann::json::array();
    for (double v : row) r.push_back(number_or_null(v));
    matrix.push_back(r);
  }
  report["correlation"] = {{"params", names}, {"matrix", matrix}};
  double mean_fit = NAN;
  std::vector<PlottedExperiment> plotted;
  report["data"] = fits(problem, result.value, "fit", mean_fit, plotted);
  report["fit_percent"] = number_or_null(mean_fit);
  std::optional<OutputErrorProblem> validation;  // outlives `plotted`'s pointers into its experiments
  if (!held_out.empty()) {
    validation.emplace(device.plant, held_out, indices);
    double mean_validation = NAN;
    report["validate"] = fits(*validation, result.value, "validate", mean_validation, plotted);
    report["validation_fit_percent"] = number_or_null(mean_validation);
  }
  nlohmann::json starts_json = nlohmann::json::array();
  for (const auto& s : result.starts) {
    starts_json.push_back({{"start", s.start}, {"value", s.value}, {"cost", number_or_null(s.cost)}, {"iterations", s.iterations}, {"status", s.status}});
  }
  report["starts"] = starts_json;
  report["best_start"] = result.best_start;
  report["iterations"] = result.iterations;
  report["gradient"] = result.gradient;
  if (!problem.has_sensitivities()) report["gradient_note"] = problem.sensitivity_note();
  report["simulations"] = problem.simulations();
  report["sensitivity_simulations"] = problem.sensitivity_simulations();
  report["residual_sd"] = result.residual_sd;
  if (!notes.empty()) report["notes"] = notes;

  if (options.has("out")) {
    const std::string out = options.get("out");
    nlohmann::json preset = read_json_file(device.plant.file);
    for (std::size_t i = 0; i < params.size(); ++i) preset["params"][params[i].name] = result.value[i];
    preset["base"] = device.plant.name;
    std::vector<std::string> files;
    for (const auto& e : data) files.push_back(e.source);
    preset["description"] = "identified by hilbench identify from " + join(files) + " (base preset " + device.plant.name + ")";
    nlohmann::json identified = {{"data", files}, {"params", names}, {"fit_percent", report["fit_percent"]}};
    if (report.contains("validation_fit_percent")) identified["validation_fit_percent"] = report["validation_fit_percent"];
    preset["identified"] = identified;
    std::ofstream file(out, std::ios::binary);
    if (!file || !(file << preset.dump(2) << "\n")) throw ConfigError(out + ": cannot write the preset");
    report["out"] = out;
  }
  if (options.has("plot")) {
    // A plot is an extra: without gnuplot (or a writable place) the fit and the preset still stand.
    const std::string png = options.get("plot");
    const std::string note = write_fit_plot(png, "hilbench identify --plant " + device.plant.name, plotted);
    if (note.empty()) {
      report["plot"] = png;
    } else {
      report["plot_note"] = note;
      std::cerr << "hilbench identify: no plot " << png << ": " << note << std::endl;
    }
  }
  report["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::cout << report.dump(2) << std::endl;
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "identify",
    .summary = "fit a plant's parameters to recorded experiments (output error) and write the unit's preset",
    .required = {"data"},
    .description =
        "Data: a packet record (serve --record, tap --record, a scenario's record.csv) or a plain CSV with the model's input\n"
        "columns sampled every --dt (measured: y_rad as the first state, columns named as states or outputs, or --measured).\n"
        "FILE@FROM:TO scores only [FROM, TO) seconds of it (the run is still simulated from its start).\n"
        "Default parameters: those the model marks identifiable (hilbench plants --show). Prints a JSON report.",
    .options = {{"plant", "NAME", "preset name or path to a plant JSON (the start and the base of --out)", "aeroshield"},
                {"data", "FILE[@FROM:TO]", "an experiment to fit", "", true},
                {"validate", "FILE[@FROM:TO]", "an experiment only to report the fit on", "", true},
                {"params", "a,b,...", "parameters to fit (default: the model's identifiable ones)", ""},
                {"start", "NAME=VALUE", "start of a parameter (default: the preset's value)", "", true},
                {"bounds", "NAME=LO:HI", "narrower bounds than the schema's", "", true},
                {"measured", "COLUMN=SIGNAL[*SCALE]", "a measured column and the state or output it is", "", true},
                {"dt", "S", "sample period of a plain CSV", "0.01"},
                {"starts", "N", "optimiser starts: the given one, then drawn around it", "4"},
                {"seed", "N", "seed of the drawn starts", "1"},
                {"max-iterations", "N", "Levenberg-Marquardt iterations per start", "60"},
                {"gradient", "auto|sensitivity|central-difference",
                 "the Jacobian: forward sensitivities where the model has them (auto), or central differences", "auto"},
                {"out", "PRESET.json", "write the identified preset (the base preset's file with the fitted values)", ""},
                {"plot", "FILE.png", "measured and simulated outputs of the fit and --validate data (gnuplot; FILE.plot.csv/.gp beside it)", ""}},
    .run = run_identify,
});

}  // namespace
}  // namespace hilbench
