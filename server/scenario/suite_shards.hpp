#pragma once
// Splitting a suite over N runners (CI matrix jobs, Kubernetes indexed jobs, Slurm array tasks, Bazel
// test shards): which shard this process is, from --shard K/N or the runner's standard environment, and
// which scenarios are its share. Deterministic: every runner computes the same split from the same list
// and durations file, with no coordination.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/stable_hash.hpp"

namespace hilbench::scenario {

struct ShardChoice {
  std::size_t index = 0;  // 0-based
  std::size_t count = 1;
  std::string source;     // where it came from: "--shard", "CI_NODE_INDEX/CI_NODE_TOTAL", ...
  std::string status_file;  // TEST_SHARD_STATUS_FILE (Bazel): touched to say sharding is supported
};

// "K/N", K in 1..N (1-based, as GitLab's CI_NODE_INDEX, twister's and Renode's --subset).
[[nodiscard]] ShardChoice parse_shard(const std::string& text);

// The shard from the environment, tried in this order (nullopt: none set):
//   CI_NODE_INDEX / CI_NODE_TOTAL                     GitLab parallel: (1-based)
//   JOB_COMPLETION_INDEX, count from shard_total or HILBENCH_SHARDS    Kubernetes Indexed Job (0-based)
//   SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT, less SLURM_ARRAY_TASK_MIN (default 0)   Slurm arrays
//   TEST_SHARD_INDEX / TEST_TOTAL_SHARDS (0-based), TEST_SHARD_STATUS_FILE     Bazel
// A variable that is set but malformed, or an index outside its count, is a ConfigError naming it.
using Environment = std::function<std::optional<std::string>(const std::string& name)>;
[[nodiscard]] std::optional<ShardChoice> shard_from_environment(const Environment& env,
                                                                std::optional<std::size_t> shard_total);

// Past runtimes in seconds by scenario name: a JSON object {"name": seconds, ...}. ConfigError naming the
// file and key for anything else.
using Durations = std::map<std::string, double>;
[[nodiscard]] Durations read_durations(const std::string& file);
void write_durations(const std::string& file, const Durations& durations);

// The shard (0-based, of `count`) each of `names` belongs to. Names with a known duration are balanced
// longest first onto the least-loaded shard (ties: the lower shard); the rest are split by a stable hash
// of the name, so a new scenario never moves the others.
[[nodiscard]] std::vector<std::size_t> assign_shards(const std::vector<std::string>& names, std::size_t count,
                                                     const Durations& durations);

using hilbench::stable_hash;  // core/stable_hash.hpp: a new scenario never moves the others

}  // namespace hilbench::scenario
