#pragma once
// One recorded experiment as `hilbench identify` fits it: the input the plant was given, with the instant
// each value started to act, and the measured signals with the instants they were sampled, both in the
// model's units. Read from a plain CSV of input and output columns (a lab's own log, such as
// ../shared/data/aeroshield_ident.csv) or from a packet record of `serve`, `tap` or a scenario
// (record_experiment.hpp turns the device's bytes back into plant inputs and angles).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plant/plant_model.hpp"

namespace hilbench {

// A measured signal: column `column` of the file, scaled into the model signal `signal` (a state, else an
// output): model value = scale · column + offset.
struct MeasuredChannel {
  std::string column;
  std::string signal;
  bool is_state = true;
  std::size_t index = 0;  // in state_specs() or output_specs()
  double scale = 1.0;
  double offset = 0.0;
  std::vector<double> values;  // in model units, one per sample
  // Where the simulation starts this state, when known better than the first sample: an encoder that
  // still reads 0 is exactly at the pose it was zeroed at, not in the middle of its first count.
  std::optional<double> start;
};

struct IdentExperiment {
  std::string source;                   // file name for messages and the report
  std::string kind;                     // "csv", "serve record", "tap record", ...
  std::vector<double> input_start_s;    // input k acts from here (increasing)
  std::vector<std::vector<double>> inputs;  // inputs[k]: one value per model input
  std::vector<double> sample_s;         // sample k is taken here: input_start_s[k] <= sample_s[k] < input_start_s[k+1]
  std::vector<MeasuredChannel> channels;
  // The samples that count ([score_begin, score_end)): a fit on part of a record still simulates it from
  // its start, so the part starts from the state the run had reached rather than from rest.
  std::size_t score_begin = 0, score_end = 0;
  [[nodiscard]] std::size_t samples() const { return sample_s.size(); }
  [[nodiscard]] std::size_t scored() const { return score_end - score_begin; }
};

// Keeps [from_s, to_s) of the record as the scored part (sample times from the first sample).
// ConfigError naming the source if the window holds no sample.
void set_score_window(IdentExperiment& e, double from_s, double to_s, const std::string& spec);

// "COLUMN=SIGNAL" or "COLUMN=SIGNAL*SCALE" (--measured): which column measures which model signal.
struct ChannelRequest {
  std::string column;
  std::string signal;
  double scale = 1.0;
  double count_offset = 0.0;  // added to the column before scaling (an encoder count's bin middle)
};
[[nodiscard]] ChannelRequest parse_channel_request(const std::string& text);

// Resolves a model signal name: a state first (what the integrator carries), else an output.
// ConfigError "WHERE: the model has no state or output 'x' (states: ...)".
void resolve_signal(const PlantModel& model, MeasuredChannel& channel, const std::string& where);

// A plain CSV: columns named as the model's inputs, sampled every dt (row k is the state at k·dt, the
// instant input row k starts, as `hilbench sim` and `fit` read it); measured columns from `requests`, or
// by default every column named as a state or output, and `y_rad` as the first state (the shared
// record's name for the angle).
[[nodiscard]] IdentExperiment read_csv_experiment(const std::filesystem::path& file, const PlantModel& model, double dt,
                                                  const std::vector<ChannelRequest>& requests);

}  // namespace hilbench
