#include "ident_experiment.hpp"

#include <algorithm>
#include <cmath>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "util/csv_table.hpp"

namespace hilbench {

namespace {

std::string names_of(std::span<const SignalSpec> specs) {
  std::string out;
  for (const auto& s : specs) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

}  // namespace

void set_score_window(IdentExperiment& e, double from_s, double to_s, const std::string& spec) {
  e.score_begin = e.samples();
  e.score_end = 0;
  const double t0 = e.sample_s.empty() ? 0.0 : e.sample_s.front();
  for (std::size_t k = 0; k < e.samples(); ++k) {
    const double t = e.sample_s[k] - t0;
    if (t >= from_s && t < to_s) {
      e.score_begin = std::min(e.score_begin, k);
      e.score_end = k + 1;
    }
  }
  if (e.score_end <= e.score_begin) {
    throw ConfigError(spec + ": no sample in [" + format_number(from_s) + ", " + format_number(to_s) + ") s (the record spans " +
                      format_number(e.samples() ? e.sample_s.back() - t0 : 0.0) + " s)");
  }
}

ChannelRequest parse_channel_request(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw ConfigError("--measured " + text + ": expected COLUMN=SIGNAL or COLUMN=SIGNAL*SCALE");
  }
  ChannelRequest request{text.substr(0, eq), text.substr(eq + 1), 1.0, 0.0};
  if (const auto star = request.signal.find('*'); star != std::string::npos) {
    const std::string scale = request.signal.substr(star + 1);
    request.signal.resize(star);
    char* end = nullptr;
    request.scale = std::strtod(scale.c_str(), &end);
    if (scale.empty() || end != scale.c_str() + scale.size() || !std::isfinite(request.scale) || request.scale == 0.0) {
      throw ConfigError("--measured " + text + ": scale '" + scale + "' is not a non-zero number");
    }
  }
  return request;
}

void resolve_signal(const PlantModel& model, MeasuredChannel& channel, const std::string& where) {
  const std::size_t npos = static_cast<std::size_t>(-1);
  if (const std::size_t s = index_of_signal(model.state_specs(), channel.signal); s != npos) {
    channel.is_state = true;
    channel.index = s;
    return;
  }
  if (const std::size_t o = index_of_signal(model.output_specs(), channel.signal); o != npos) {
    channel.is_state = false;
    channel.index = o;
    return;
  }
  throw ConfigError(where + ": the model " + model.model_name() + " has no state or output '" + channel.signal +
                    "' (states: " + names_of(model.state_specs()) + "; outputs: " + names_of(model.output_specs()) + ")");
}

IdentExperiment read_csv_experiment(const std::filesystem::path& file, const PlantModel& model, double dt,
                                    const std::vector<ChannelRequest>& requests) {
  if (!(dt > 0.0)) throw ConfigError("--dt: must be > 0");
  const CsvTable table = read_csv(file);
  IdentExperiment e;
  e.source = file.string();
  e.kind = "csv";
  const auto has_column = [&](const std::string& name) {
    return std::find(table.header.begin(), table.header.end(), name) != table.header.end();
  };
  std::vector<std::vector<double>> input_columns;
  for (const auto& in : model.input_specs()) {
    if (!has_column(in.name)) {
      throw ConfigError(e.source + ": no input column '" + in.name + "' for the model " + model.model_name() +
                        " (columns: " + join(table.header, ", ") + ")");
    }
    input_columns.push_back(table.numeric_column(in.name));
  }
  std::vector<ChannelRequest> wanted = requests;
  if (wanted.empty()) {
    for (const auto& name : table.header) {
      const bool known = index_of_signal(model.state_specs(), name) != static_cast<std::size_t>(-1) ||
                         index_of_signal(model.output_specs(), name) != static_cast<std::size_t>(-1);
      if (known) wanted.push_back({name, name, 1.0, 0.0});
    }
    if (has_column("y_rad") && !model.state_specs().empty()) wanted.push_back({"y_rad", model.state_specs()[0].name, 1.0, 0.0});
  }
  if (wanted.empty()) {
    throw ConfigError(e.source + ": no measured column (expected y_rad or a column named as a state or output of " +
                      model.model_name() + ": " + names_of(model.state_specs()) + "; or name one with --measured COLUMN=SIGNAL)");
  }
  for (const auto& request : wanted) {
    if (!has_column(request.column)) {
      throw ConfigError(e.source + ": no measured column '" + request.column + "' (columns: " + join(table.header, ", ") + ")");
    }
    MeasuredChannel channel{.column = request.column, .signal = request.signal, .scale = request.scale, .values = {}, .start = {}};
    resolve_signal(model, channel, e.source + ": --measured " + request.column);
    for (double v : table.numeric_column(request.column)) channel.values.push_back(request.scale * v);
    e.channels.push_back(std::move(channel));
  }
  const std::size_t n = table.rows.size();
  for (std::size_t k = 0; k < n; ++k) {
    e.input_start_s.push_back(static_cast<double>(k) * dt);
    e.sample_s.push_back(static_cast<double>(k) * dt);
    std::vector<double> u;
    for (const auto& column : input_columns) u.push_back(column[k]);
    e.inputs.push_back(std::move(u));
  }
  e.score_end = n;
  return e;
}

}  // namespace hilbench
