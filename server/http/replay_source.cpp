#include "replay_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "util/csv_table.hpp"

namespace hilbench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double cell_number(const std::string& text) {
  if (text.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() ? v : kNaN;
}

// Record columns name the true state with a "_true" mark (theta_true_rad, alpha_rad_true); the page
// knows plant signals by their plant names, so the mark is taken out.
std::string plant_name_of(std::string name) {
  if (const auto at = name.find("_true"); at != std::string::npos) name.erase(at, 5);
  return name;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

ReplaySource::ReplaySource(const std::filesystem::path& file, double speed, bool loop) : file_(file), speed_(speed), loop_(loop) {
  if (!(speed > 0 && speed <= 1000)) throw ConfigError("--speed: expected a factor in (0, 1000], got " + format_number(speed));
  const CsvTable table = read_csv(file);
  const auto has = [&](const char* name) { return std::find(table.header.begin(), table.header.end(), name) != table.header.end(); };
  std::size_t time_column = 0;
  if (has("packet") && has("reply_done_model_s")) {
    format_ = Format::record;
    time_column = table.column("reply_done_model_s");
  } else if (!table.header.empty() && table.header.front() == "t_s") {
    format_ = Format::trace;
  } else {
    throw ConfigError(file.string() + ": not a recording: expected a `serve --record` CSV (columns packet, ..., reply_done_model_s) "
                      "or a scenario trace.csv (first column t_s)");
  }
  if (table.rows.empty()) throw ConfigError(file.string() + ": no rows to replay");
  columns_ = table.header;

  // Which column feeds which part of the frame.
  bool in_telemetry = false;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const std::string& name = columns_[c];
    if (format_ == Format::record) {
      if (name == "time") in_telemetry = true;  // every binary layout starts with the loop's micros()
      if (name == "cmd_arrival_model_s") in_telemetry = false;
      if (name == "packet" || name == "rx_hex" || name == "tx_hex" || name.ends_with("_wall_s") || name.ends_with("_model_s")) continue;
      if (name == "boot") {
        boot_column_ = c;
        continue;
      }
      if (name == "delivered") {
        delivered_column_ = c;
        continue;
      }
      if (name.rfind("cmd_", 0) == 0) {
        command_columns_.push_back(c);
        channels_.push_back({"command", name.substr(4), c});
        continue;
      }
      channels_.push_back({in_telemetry ? "telemetry" : "signals", in_telemetry ? name : plant_name_of(name), c});
    } else {
      if (c == 0) continue;
      if (name.rfind("telemetry.", 0) == 0) {
        channels_.push_back({"telemetry", name.substr(10), c});
      } else if (name == "command") {
        command_columns_.push_back(c);
        channels_.push_back({"command", "control", c});
      } else {
        channels_.push_back({"signals", name, c});
      }
    }
  }
  times_.reserve(table.rows.size());
  values_.reserve(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    if (row.size() != columns_.size()) {
      throw ConfigError(file.string() + ":" + std::to_string(table.line_numbers[r]) + ": expected " + std::to_string(columns_.size()) +
                        " cells, got " + std::to_string(row.size()));
    }
    const double t = cell_number(row[time_column]);
    if (!std::isfinite(t)) {
      throw ConfigError(file.string() + ":" + std::to_string(table.line_numbers[r]) + ": column '" + columns_[time_column] + "': '" +
                        row[time_column] + "' is not a time in seconds");
    }
    if (!times_.empty() && t < times_.back()) {
      throw ConfigError(file.string() + ":" + std::to_string(table.line_numbers[r]) + ": time goes backwards (" + format_number(t) +
                        " s after " + format_number(times_.back()) + " s)");
    }
    times_.push_back(t);
    std::vector<double> v(columns_.size(), kNaN);
    for (std::size_t c = 0; c < row.size(); ++c) v[c] = cell_number(row[c]);
    // Counters up to each row, as the live session would have shown them then.
    Counts n = counts_.empty() ? Counts{} : counts_.back();
    // A record marks boot packets; a trace's first row (t = 0) is the boot packet, before any command.
    const bool boot = boot_column_ != SIZE_MAX ? v[boot_column_] != 0 : (format_ == Format::trace && r == 0);
    for (const std::size_t c : command_columns_) {
      if (!boot && !std::isfinite(v[c])) ++n.nonfinite;
    }
    if (boot && boot_column_ != SIZE_MAX) ++n.resets;
    if (delivered_column_ != SIZE_MAX && v[delivered_column_] == 0) ++n.lost;
    counts_.push_back(n);
    values_.push_back(std::move(v));
  }
}

nlohmann::json ReplaySource::info() const {
  nlohmann::json signals = nlohmann::json::array(), telemetry = nlohmann::json::array();
  for (const auto& ch : channels_) {
    if (ch.group == "signals") signals.push_back({{"name", ch.name}});
    if (ch.group == "telemetry") telemetry.push_back({{"name", ch.name}});
  }
  return {{"mode", "replay"},
          {"file", file_.filename().string()},
          {"format", format_ == Format::record ? "record" : "trace"},
          {"rows", rows()},
          {"duration_s", duration_s()},
          {"signals", signals},
          {"telemetry", telemetry},
          {"board_inputs", nlohmann::json::array()},
          {"faults", nlohmann::json::array()},
          {"tap", false},
          {"controls", false}};
}

void ReplaySource::advance(std::chrono::steady_clock::time_point now) {
  if (!started_) {
    started_ = true;
    last_ = now;
  }
  const double elapsed = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  if (!playing_) return;
  position_s_ += elapsed * speed_;
  if (position_s_ >= duration_s()) {
    if (loop_ && duration_s() > 0) {
      position_s_ = std::fmod(position_s_, duration_s());
      ++seeks_;
    } else {
      position_s_ = duration_s();
      playing_ = false;  // the end: the page shows the last instant until told to play again
    }
  }
}

std::size_t ReplaySource::row_at(double position_s) const {
  const double t = times_.front() + position_s;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  return it == times_.begin() ? 0 : static_cast<std::size_t>(it - times_.begin()) - 1;
}

nlohmann::json ReplaySource::sample() { return sample_at(std::chrono::steady_clock::now()); }

nlohmann::json ReplaySource::sample_at(std::chrono::steady_clock::time_point now) {
  advance(now);
  const std::size_t r = row_at(position_s_);
  const auto& v = values_[r];
  nlohmann::json signals = nlohmann::json::object(), telemetry = nlohmann::json::object(), command = nlohmann::json::object();
  for (const auto& ch : channels_) {
    nlohmann::json& group = ch.group == "signals" ? signals : ch.group == "telemetry" ? telemetry : command;
    group[ch.name] = number_or_null(v[ch.column]);
  }
  const Counts& n = counts_[r];
  nlohmann::json frame = {{"t_s", times_[r] - times_.front()},
                          {"signals", signals},
                          {"telemetry", telemetry},
                          {"command", command},
                          {"counters", {{"packets_sent", r + 1 - n.lost}, {"nonfinite_commands", n.nonfinite}, {"resets", n.resets}, {"packets_lost", n.lost}}},
                          {"replay", {{"position_s", position_s_}, {"duration_s", duration_s()}, {"playing", playing_}, {"speed", speed_},
                                      {"row", r}, {"rows", rows()}, {"seeks", seeks_}}}};
  return frame;
}

nlohmann::json ReplaySource::control(const nlohmann::json& request) {
  const std::string cmd = request.contains("cmd") && request.at("cmd").is_string() ? request.at("cmd").get<std::string>() : "";
  const auto number = [&](const char* key) {
    if (!request.contains(key) || !request.at(key).is_number()) throw ConfigError(cmd + "." + key + ": expected a number");
    return request.at(key).get<double>();
  };
  if (cmd == "play") {
    if (position_s_ >= duration_s()) {
      position_s_ = 0;  // play at the end starts over
      ++seeks_;
    }
    playing_ = true;
  } else if (cmd == "pause") {
    playing_ = false;
  } else if (cmd == "seek") {
    const double t = number("t_s");
    if (!(t >= 0 && t <= duration_s())) {
      throw ConfigError("seek.t_s: " + format_number(t) + " is outside the recording [0, " + format_number(duration_s()) + "]");
    }
    position_s_ = t;
    ++seeks_;
  } else if (cmd == "speed") {
    const double x = number("x");
    if (!(x > 0 && x <= 1000)) throw ConfigError("speed.x: expected a factor in (0, 1000], got " + format_number(x));
    speed_ = x;
  } else {
    throw ConfigError("replay is read-only: '" + cmd + "' would change a running device (known here: play, pause, seek, speed)");
  }
  return {{"playing", playing_}, {"position_s", position_s_}, {"speed", speed_}};
}

}  // namespace hilbench
