// Suite sharding: the shards of a suite are disjoint and cover it for every count, past durations
// balance them to near the ideal makespan, and each CI runner's shard variables are read (or refused
// with a message naming the variable).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "core/config_error.hpp"
#include "scenario/suite_shards.hpp"
#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::scenario {
namespace {

namespace fs = std::filesystem;

fs::path scenarios() { return fs::path(test::source_dir()) / "fixtures" / "scenarios"; }

std::vector<std::string> shipped_names() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(scenarios())) {
    if (e.is_regular_file() && e.path().extension() == ".json") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The shipped suite's run times as measured by `hilbench suite fixtures/scenarios -j 1 --durations-out`.
Durations shipped_durations() {
  return read_durations((fs::path(test::source_dir()) / "tests" / "scenario" / "shipped_suite_durations.json").string());
}

// 200 synthetic scenarios, seconds log-uniform over 0.05..60 (a mix of lockstep and real-clock runs).
std::pair<std::vector<std::string>, Durations> synthetic(std::size_t n) {
  std::mt19937_64 rng(20);
  std::vector<std::string> names;
  Durations d;
  for (std::size_t i = 0; i < n; ++i) {
    names.push_back("synthetic-" + std::to_string(i));
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    d[names.back()] = 0.05 * std::pow(1200.0, u);
  }
  return {names, d};
}

void expect_partition(const std::vector<std::string>& names, const Durations& durations) {
  for (std::size_t count = 1; count <= 7; ++count) {
    const auto shard = assign_shards(names, count, durations);
    ASSERT_EQ(shard.size(), names.size());
    std::vector<std::size_t> per(count, 0);
    for (const std::size_t s : shard) {
      ASSERT_LT(s, count);
      ++per[s];
    }
    // Each scenario in exactly one shard: the union is the suite and the shards are disjoint.
    EXPECT_EQ(std::accumulate(per.begin(), per.end(), std::size_t{0}), names.size());
    // Every runner computes the same split.
    EXPECT_EQ(assign_shards(names, count, durations), shard);
  }
}

TEST(SuiteShards, ShardsAreDisjointAndCoverTheSuiteForOneToSevenShardsWithAndWithoutDurations) {
  const auto shipped = shipped_names();
  ASSERT_GE(shipped.size(), 20u);
  expect_partition(shipped, {});
  expect_partition(shipped, shipped_durations());
  const auto [names, durations] = synthetic(200);
  expect_partition(names, {});
  expect_partition(names, durations);
  // Half the synthetic durations known, half not: both rules at once.
  Durations half;
  for (std::size_t i = 0; i < names.size(); i += 2) half[names[i]] = durations.at(names[i]);
  expect_partition(names, half);
}

// The longest shard against the ideal makespan: no split can beat the total over N, nor the longest one.
void expect_balanced(const std::vector<std::string>& names, const Durations& durations, const char* what) {
  double total = 0, longest = 0;
  for (const auto& n : names) {
    total += durations.at(n);
    longest = std::max(longest, durations.at(n));
  }
  for (std::size_t count = 2; count <= 7; ++count) {
    const auto shard = assign_shards(names, count, durations);
    std::vector<double> load(count, 0.0);
    for (std::size_t i = 0; i < names.size(); ++i) load[shard[i]] += durations.at(names[i]);
    const double makespan = *std::max_element(load.begin(), load.end());
    const double ideal = std::max(total / static_cast<double>(count), longest);
    EXPECT_LE(makespan, 1.10 * ideal) << what << ", " << count << " shards: " << makespan << " s against " << ideal << " s";
  }
}

TEST(SuiteShards, WithPastDurationsTheLongestShardIsWithinTenPercentOfTheIdeal) {
  const auto shipped = shipped_names();
  const Durations measured = shipped_durations();
  for (const auto& n : shipped) ASSERT_TRUE(measured.contains(n)) << n << " is missing from shipped_suite_durations.json";
  expect_balanced(shipped, measured, "the shipped suite");
  const auto [names, durations] = synthetic(200);
  expect_balanced(names, durations, "200 synthetic scenarios");
  // The shipped suite and the synthetic one together.
  std::vector<std::string> both = shipped;
  both.insert(both.end(), names.begin(), names.end());
  Durations all = measured;
  all.insert(durations.begin(), durations.end());
  expect_balanced(both, all, "both");
}

TEST(SuiteShards, AScenarioWithoutAPastDurationNeverMovesTheOthers) {
  const auto names = synthetic(50).first;
  const auto before = assign_shards(names, 4, {});
  std::vector<std::string> more = names;
  more.push_back("a-new-scenario");
  const auto after = assign_shards(more, 4, {});
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(after[i], before[i]) << names[i];
  EXPECT_EQ(stable_hash(""), 14695981039346656037ULL);  // FNV-1a's offset basis
  EXPECT_EQ(stable_hash("a"), 0xaf63dc4c8601ec8cULL);    // FNV-1a 64 of "a"
}

TEST(SuiteShards, ShardTextIsOneBasedAndBadTextIsNamed) {
  const ShardChoice c = parse_shard("2/4");
  EXPECT_EQ(c.index, 1u);
  EXPECT_EQ(c.count, 4u);
  for (const char* bad : {"0/4", "5/4", "2", "2/0", "a/b", "2/4/6", "-1/4", ""}) {
    try {
      (void)parse_shard(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard: expected K/N with 1 <= K <= N"), std::string::npos) << e.what();
    }
  }
}

TEST(SuiteShards, EachRunnersVariablesAreRead) {
  const auto from = [](std::map<std::string, std::string> vars, std::optional<std::size_t> total = std::nullopt) {
    return shard_from_environment(
        [vars](const std::string& name) -> std::optional<std::string> {
          const auto it = vars.find(name);
          return it == vars.end() ? std::nullopt : std::optional<std::string>(it->second);
        },
        total);
  };
  EXPECT_FALSE(from({}));
  auto c = from({{"CI_NODE_INDEX", "3"}, {"CI_NODE_TOTAL", "5"}});  // GitLab: 1-based
  ASSERT_TRUE(c);
  EXPECT_EQ(std::make_pair(c->index, c->count), std::make_pair(std::size_t{2}, std::size_t{5}));
  EXPECT_EQ(c->source, "CI_NODE_INDEX/CI_NODE_TOTAL");
  c = from({{"JOB_COMPLETION_INDEX", "0"}}, 3);  // Kubernetes: 0-based, count from --shard-total
  EXPECT_EQ(std::make_pair(c->index, c->count), std::make_pair(std::size_t{0}, std::size_t{3}));
  c = from({{"JOB_COMPLETION_INDEX", "2"}, {"HILBENCH_SHARDS", "3"}});
  EXPECT_EQ(std::make_pair(c->index, c->count), std::make_pair(std::size_t{2}, std::size_t{3}));
  c = from({{"SLURM_ARRAY_TASK_ID", "11"}, {"SLURM_ARRAY_TASK_MIN", "10"}, {"SLURM_ARRAY_TASK_COUNT", "4"}});
  EXPECT_EQ(std::make_pair(c->index, c->count), std::make_pair(std::size_t{1}, std::size_t{4}));
  c = from({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}});
  EXPECT_EQ(c->index, 3u);
  c = from({{"TEST_SHARD_INDEX", "1"}, {"TEST_TOTAL_SHARDS", "2"}, {"TEST_SHARD_STATUS_FILE", "/tmp/x"}});  // Bazel
  EXPECT_EQ(std::make_pair(c->index, c->count), std::make_pair(std::size_t{1}, std::size_t{2}));
  EXPECT_EQ(c->status_file, "/tmp/x");

  for (const auto& [vars, message] : std::vector<std::pair<std::map<std::string, std::string>, std::string>>{
           {{{"CI_NODE_INDEX", "0"}, {"CI_NODE_TOTAL", "2"}}, "CI_NODE_INDEX=0: GitLab counts from 1"},
           {{{"CI_NODE_INDEX", "3"}, {"CI_NODE_TOTAL", "2"}}, "shard index 2 (0-based) is outside 2 shards"},
           {{{"CI_NODE_INDEX", "x"}, {"CI_NODE_TOTAL", "2"}}, "CI_NODE_INDEX='x': expected a whole number"},
           {{{"CI_NODE_INDEX", "1"}}, "CI_NODE_TOTAL is not set"},
           {{{"JOB_COMPLETION_INDEX", "1"}}, "give --shard-total N or HILBENCH_SHARDS"},
           {{{"SLURM_ARRAY_TASK_ID", "1"}}, "SLURM_ARRAY_TASK_COUNT is not set"},
           {{{"TEST_TOTAL_SHARDS", "2"}}, "TEST_SHARD_INDEX is not set"}}) {
    try {
      (void)from(vars);
      ADD_FAILURE() << message << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(SuiteShards, DurationsFilesRoundTripAndBadOnesAreNamed) {
  test::TempDir dir;
  const auto file = (dir / "d.json").string();
  write_durations(file, {{"a", 1.25}, {"b", 0.5}});
  EXPECT_EQ(read_durations(file), (Durations{{"a", 1.25}, {"b", 0.5}}));
  std::ofstream(dir / "bad.json") << R"({"a": -1})";
  try {
    (void)read_durations((dir / "bad.json").string());
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: \"a\": expected seconds (a number >= 0), got -1"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "list.json") << "[1, 2]";
  EXPECT_THROW((void)read_durations((dir / "list.json").string()), ConfigError);
  EXPECT_THROW((void)read_durations((dir / "missing.json").string()), ConfigError);
}

}  // namespace
}  // namespace hilbench::scenario
