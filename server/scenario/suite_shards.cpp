#include "suite_shards.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>

#include "core/config_error.hpp"

namespace hilbench::scenario {

namespace {

// A whole non-negative number, or nullopt.
std::optional<std::size_t> whole(const std::string& text) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

std::size_t require_whole(const Environment& env, const std::string& name) {
  const auto text = env(name);
  if (!text) throw ConfigError(name + " is not set (needed with the shard index)");
  const auto v = whole(*text);
  if (!v) throw ConfigError(name + "='" + *text + "': expected a whole number");
  return *v;
}

ShardChoice checked(std::size_t index, std::size_t count, std::string source) {
  if (count < 1) throw ConfigError(source + ": the shard count must be at least 1");
  if (index >= count) {
    throw ConfigError(source + ": shard index " + std::to_string(index) + " (0-based) is outside " +
                      std::to_string(count) + " shards");
  }
  return {index, count, std::move(source), {}};
}

}  // namespace

ShardChoice parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : whole(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : whole(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *k < 1 || *k > *n) {
    throw ConfigError("--shard: expected K/N with 1 <= K <= N (e.g. 2/4), got '" + text + "'");
  }
  return {*k - 1, *n, "--shard", {}};
}

std::optional<ShardChoice> shard_from_environment(const Environment& env, std::optional<std::size_t> shard_total) {
  if (env("CI_NODE_INDEX")) {
    const std::size_t index = require_whole(env, "CI_NODE_INDEX");
    if (index < 1) throw ConfigError("CI_NODE_INDEX=0: GitLab counts from 1");
    return checked(index - 1, require_whole(env, "CI_NODE_TOTAL"), "CI_NODE_INDEX/CI_NODE_TOTAL");
  }
  if (env("JOB_COMPLETION_INDEX")) {
    const std::size_t index = require_whole(env, "JOB_COMPLETION_INDEX");
    if (shard_total) return checked(index, *shard_total, "JOB_COMPLETION_INDEX and --shard-total");
    if (!env("HILBENCH_SHARDS")) {
      throw ConfigError("JOB_COMPLETION_INDEX is set but not the shard count: give --shard-total N or HILBENCH_SHARDS "
                        "(the Job's completions)");
    }
    return checked(index, require_whole(env, "HILBENCH_SHARDS"), "JOB_COMPLETION_INDEX and HILBENCH_SHARDS");
  }
  if (env("SLURM_ARRAY_TASK_ID")) {
    const std::size_t id = require_whole(env, "SLURM_ARRAY_TASK_ID");
    const std::size_t min = env("SLURM_ARRAY_TASK_MIN") ? require_whole(env, "SLURM_ARRAY_TASK_MIN") : 0;
    if (id < min) throw ConfigError("SLURM_ARRAY_TASK_ID is below SLURM_ARRAY_TASK_MIN");
    return checked(id - min, require_whole(env, "SLURM_ARRAY_TASK_COUNT"), "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");
  }
  if (env("TEST_SHARD_INDEX") || env("TEST_TOTAL_SHARDS")) {
    ShardChoice c = checked(require_whole(env, "TEST_SHARD_INDEX"), require_whole(env, "TEST_TOTAL_SHARDS"),
                            "TEST_SHARD_INDEX/TEST_TOTAL_SHARDS");
    if (const auto status = env("TEST_SHARD_STATUS_FILE")) c.status_file = *status;
    return c;
  }
  return std::nullopt;
}

Durations read_durations(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot read the durations file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(file + ": invalid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object()) throw ConfigError(file + ": expected an object of scenario name -> seconds");
  Durations out;
  for (const auto& [name, value] : j.items()) {
    if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0) {
      throw ConfigError(file + ": \"" + name + "\": expected seconds (a number >= 0), got " + value.dump());
    }
    out[name] = value.get<double>();
  }
  return out;
}

void write_durations(const std::string& file, const Durations& durations) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, seconds] : durations) j[name] = std::round(seconds * 1e3) / 1e3;
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  if (!out) throw ConfigError(file + ": cannot write the durations file");
}

std::vector<std::size_t> assign_shards(const std::vector<std::string>& names, std::size_t count,
                                       const Durations& durations) {
  std::vector<std::size_t> shard(names.size(), 0);
  if (count <= 1) return shard;
  std::vector<std::size_t> known;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (durations.contains(names[i])) {
      known.push_back(i);
    } else {
      shard[i] = static_cast<std::size_t>(stable_hash(names[i]) % count);
    }
  }
  // Longest processing time first (Graham): within 4/3 of the optimal makespan, and close to the ideal
  // when there are many more scenarios than shards. Ties broken by name, so every runner agrees.
  std::sort(known.begin(), known.end(), [&](std::size_t a, std::size_t b) {
    const double da = durations.at(names[a]), db = durations.at(names[b]);
    return da != db ? da > db : names[a] < names[b];
  });
  std::vector<double> load(count, 0.0);
  for (const std::size_t i : known) {
    const auto least = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    shard[i] = least;
    load[least] += durations.at(names[i]);
  }
  return shard;
}

}  // namespace hilbench::scenario
