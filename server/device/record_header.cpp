#include "record_header.hpp"

#include <cstdio>
#include <ctime>

#include "core/config_error.hpp"
#include "core/fixtures_path.hpp"
#include "core/json_reader.hpp"
#include "core/stable_hash.hpp"
#include "core/text.hpp"
#include "core/version.hpp"

namespace hilbench {

namespace {

std::string hex64(std::uint64_t h) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// The keys of the header's "options" object, as DeviceOptions names them.
nlohmann::json options_json(const DeviceOptions& o) {
  nlohmann::json j = {{"seed", o.seed},
                      {"boot_ms", o.boot_ms},
                      {"micros_start_us", o.micros_start_us},
                      {"lockstep_ts_s", o.lockstep_ts_s},
                      {"baud_auto", o.baud_auto},
                      {"faults", o.faults},
                      {"integrator", o.integrator}};
  const auto optional = [&j](const char* key, const auto& value) {
    j[key] = value ? nlohmann::json(*value) : nlohmann::json(nullptr);
  };
  optional("baud", o.baud);
  optional("reset_on_open", o.reset_on_open);
  optional("i2c_read_us", o.i2c_read_us);
  optional("i2c_jitter", o.i2c_jitter);
  optional("loop_jitter", o.loop_jitter);
  optional("pwm", o.pwm);
  return j;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// A preset is named by its name (found in any installation's fixtures), any other plant file by its path.
std::string plant_reference(const PlantDefinition& plant) {
  try {
    const FixtureFile preset = locate_fixture("plant", "plants", plant.name);
    if (preset.preset && std::filesystem::equivalent(preset.file, plant.file)) return plant.name;
  } catch (const std::exception&) {
  }
  return std::filesystem::absolute(plant.file).string();
}

}  // namespace

std::string plant_hash(const PlantDefinition& plant) {
  const nlohmann::json what = {{"model", plant.model->model_name()},
                               {"params", plant.model->parameters().to_json()},
                               {"integrator", to_json(plant.integrator)}};
  return hex64(stable_hash(what.dump()));
}

std::string device_hash(const DeviceSpec& spec) {
  return hex64(stable_hash(nlohmann::json{{"device", spec.device_json}, {"protocol", spec.protocol.name}}.dump()));
}

nlohmann::json record_header(const DeviceSpec& spec, const DeviceOptions& options) {
  return {{"hilbench", hilbench_version()},
          {"revision", hilbench_revision()},
          {"recorded_at", utc_now()},
          {"plant", plant_reference(spec.plant)},
          {"plant_hash", plant_hash(spec.plant)},
          {"device", spec.device},
          {"device_hash", device_hash(spec)},
          {"protocol", spec.protocol.name},
          {"clock", options.lockstep_ts_s > 0 ? "lockstep" : "real"},
          {"options", options_json(options)}};
}

RecordHeader parse_record_header(const nlohmann::json& header, const std::string& where) {
  require_object(header, where);
  static const std::vector<std::string> required{"format", "hilbench", "revision", "plant", "plant_hash", "device", "device_hash",
                                                 "protocol", "options", "wall_epoch_ns", "model_epoch_ns"};
  std::vector<std::string> missing;
  for (const auto& key : required) {
    if (!header.contains(key)) missing.push_back(key);
  }
  const nlohmann::json* o = header.contains("options") && header.at("options").is_object() ? &header.at("options") : nullptr;
  static const std::vector<std::string> option_keys{"seed", "boot_ms", "micros_start_us", "lockstep_ts_s", "baud", "baud_auto", "reset_on_open",
                                                    "i2c_read_us", "i2c_jitter", "loop_jitter", "pwm", "faults", "integrator"};
  if (o != nullptr) {
    for (const auto& key : option_keys) {
      if (!o->contains(key)) missing.push_back("options." + key);
    }
  }
  if (!missing.empty()) {
    throw ConfigError(where + " lacks what a rerun needs: " + join(missing) +
                      " (a record written by `serve --record` or a scenario of hilbench 0.1.0 or later has them all)");
  }
  RecordHeader h;
  h.format = static_cast<int>(require_number_in(header.at("format"), 1, 1000, key_path(where, "format")));
  h.hilbench = require_string(header, "hilbench", where);
  h.revision = require_string(header, "revision", where);
  h.plant = require_string(header, "plant", where);
  h.plant_hash = require_string(header, "plant_hash", where);
  h.device = require_string(header, "device", where);
  h.device_hash = require_string(header, "device_hash", where);
  h.protocol = require_string(header, "protocol", where);
  // Within what an int64 of nanoseconds holds (292 years), checked before the conversion: a number past
  // it made the cast undefined (found by fuzz_rerun_record).
  constexpr double kEpochBoundNs = 9.2e18;
  h.wall_epoch_ns = static_cast<std::int64_t>(
      require_number_in(header.at("wall_epoch_ns"), -kEpochBoundNs, kEpochBoundNs, key_path(where, "wall_epoch_ns")));
  h.model_epoch_ns = static_cast<std::int64_t>(
      require_number_in(header.at("model_epoch_ns"), -kEpochBoundNs, kEpochBoundNs, key_path(where, "model_epoch_ns")));
  if (header.at("wall_epoch_ns").is_number_integer()) h.wall_epoch_ns = header.at("wall_epoch_ns").get<std::int64_t>();
  if (header.at("model_epoch_ns").is_number_integer()) h.model_epoch_ns = header.at("model_epoch_ns").get<std::int64_t>();

  const std::string ow = key_path(where, "options");
  DeviceOptions& d = h.options;
  if (!o->at("seed").is_number_unsigned()) throw ConfigError(key_path(ow, "seed") + ": expected an unsigned integer");
  d.seed = o->at("seed").get<std::uint64_t>();
  d.boot_ms = require_number_in(o->at("boot_ms"), 0, 1e7, key_path(ow, "boot_ms"));
  d.micros_start_us = static_cast<std::uint32_t>(require_number_in(o->at("micros_start_us"), 0, 4294967295.0, key_path(ow, "micros_start_us")));
  d.lockstep_ts_s = require_number_in(o->at("lockstep_ts_s"), 0, 3600, key_path(ow, "lockstep_ts_s"));
  d.baud_auto = require_boolean(o->at("baud_auto"), key_path(ow, "baud_auto"));
  if (!o->at("baud").is_null()) d.baud = static_cast<long>(require_number_in(o->at("baud"), 1, 1e8, key_path(ow, "baud")));
  if (!o->at("reset_on_open").is_null()) d.reset_on_open = require_boolean(o->at("reset_on_open"), key_path(ow, "reset_on_open"));
  if (!o->at("i2c_read_us").is_null()) d.i2c_read_us = require_number_in(o->at("i2c_read_us"), 0, 1e6, key_path(ow, "i2c_read_us"));
  if (!o->at("i2c_jitter").is_null()) d.i2c_jitter = require_string_value(o->at("i2c_jitter"), key_path(ow, "i2c_jitter"));
  if (!o->at("loop_jitter").is_null()) d.loop_jitter = require_string_value(o->at("loop_jitter"), key_path(ow, "loop_jitter"));
  if (!o->at("pwm").is_null()) d.pwm = require_string_value(o->at("pwm"), key_path(ow, "pwm"));
  const nlohmann::json& faults = o->at("faults");
  if (!faults.is_array()) throw ConfigError(key_path(ow, "faults") + ": expected an array of fault texts");
  for (const auto& f : faults) d.faults.push_back(require_string_value(f, key_path(ow, "faults")));
  d.integrator = require_object(o->at("integrator"), key_path(ow, "integrator"));
  return h;
}

}  // namespace hilbench
