#pragma once
// `hilbench replay`: a recorded run played back into the dashboard. Reads either a `serve --record`
// packet record or a scenario's trace.csv, and turns the row at the playback position into the same
// frame shape the live session streams (signals by plant name, telemetry fields, command, counters),
// so one page draws both. Playback follows the wall clock times --speed; the page can pause, play,
// seek and change the speed (its only actions: a recording cannot be tapped).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hilbench {

class ReplaySource {
 public:
  enum class Format { record, trace };

  // ConfigError naming the file when it is neither format or has no rows.
  explicit ReplaySource(const std::filesystem::path& file, double speed = 1.0, bool loop = false);

  [[nodiscard]] nlohmann::json info() const;
  // The frame at the playback position now (advances the position while playing).
  [[nodiscard]] nlohmann::json sample();
  [[nodiscard]] nlohmann::json sample_at(std::chrono::steady_clock::time_point now);
  // play, pause, seek {t_s}, speed {x}; ConfigError for anything else (read-only) or a bad value.
  [[nodiscard]] nlohmann::json control(const nlohmann::json& request);

  [[nodiscard]] Format format() const { return format_; }
  [[nodiscard]] std::size_t rows() const { return times_.size(); }
  [[nodiscard]] double duration_s() const { return times_.empty() ? 0.0 : times_.back() - times_.front(); }
  [[nodiscard]] double position_s() const { return position_s_; }

 private:
  struct Channel {
    std::string group;  // "signals", "telemetry", "command"
    std::string name;
    std::size_t column;
  };
  void advance(std::chrono::steady_clock::time_point now);
  [[nodiscard]] std::size_t row_at(double position_s) const;

  std::filesystem::path file_;
  Format format_ = Format::trace;
  std::vector<double> times_;               // per row, seconds (as in the file)
  std::vector<std::vector<double>> values_; // per row, per numeric column (NaN where not a number)
  std::vector<std::string> columns_;
  struct Counts {
    std::uint64_t nonfinite = 0, resets = 0, lost = 0;
  };
  std::vector<Counts> counts_;  // cumulative, per row
  std::vector<Channel> channels_;
  std::vector<std::size_t> command_columns_;
  std::size_t boot_column_ = SIZE_MAX, delivered_column_ = SIZE_MAX;
  double speed_ = 1.0;
  bool loop_ = false;
  bool playing_ = true;
  double position_s_ = 0.0;
  std::uint64_t seeks_ = 0;  // the page clears its plots when this changes
  std::chrono::steady_clock::time_point last_{};
  bool started_ = false;
};

}  // namespace hilbench
