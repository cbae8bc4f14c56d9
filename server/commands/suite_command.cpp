// hilbench suite: many scenarios, N at a time, each in its own `hilbench run` child process (a crash or
// a hung host in one cannot take the others down), collected into one JUnit file.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <cstdlib>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "scenario/junit_writer.hpp"
#include "scenario/scenario_file.hpp"
#include "scenario/suite_shards.hpp"

extern char** environ;

namespace hilbench {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> collect(const std::vector<std::string>& args) {
  std::vector<fs::path> files;
  for (const auto& a : args) {
    const fs::path p(a);
    if (fs::is_directory(p)) {
      // The folder's own *.json (subfolders such as failing/ and hosts/ are not part of the suite).
      std::vector<fs::path> in;
      for (const auto& e : fs::directory_iterator(p)) {
        if (e.is_regular_file() && e.path().extension() == ".json") in.push_back(e.path());
      }
      std::sort(in.begin(), in.end());
      files.insert(files.end(), in.begin(), in.end());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      throw ConfigError(a + ": no such scenario file or folder");
    }
  }
  if (files.empty()) throw ConfigError("no scenario files found");
  return files;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Job {
  fs::path file, dir;
  std::string name;
  std::chrono::steady_clock::time_point started;
};

scenario::JunitCase collect_result(const Job& job, int exit_code, double seconds) {
  scenario::JunitCase c;
  c.name = job.name;
  c.file = job.file.string();
  c.time_s = seconds;
  const fs::path result_file = job.dir / "result.json";
  if ((exit_code == 0 || exit_code == 1) && fs::exists(result_file)) {
    try {
      const auto j = nlohmann::json::parse(read_text(result_file));
      c.name = j.at("name").get<std::string>();
      for (const auto& a : j.at("assertions")) {
        c.lines.push_back(a.at("line").get<std::string>());
        if (!a.at("pass").get<bool>() && c.message.empty()) c.message = a.at("line").get<std::string>();
      }
      c.outcome = exit_code == 0 ? scenario::JunitCase::Outcome::pass : scenario::JunitCase::Outcome::fail;
      return c;
    } catch (const std::exception& e) {
      c.message = "unreadable result.json: " + std::string(e.what());
    }
  }
  c.outcome = scenario::JunitCase::Outcome::error;
  std::string log = read_text(job.dir / "run.log");
  while (!log.empty() && log.back() == '\n') log.pop_back();
  if (c.message.empty()) c.message = "could not run (exit " + std::to_string(exit_code) + ")";
  c.lines = {log};
  return c;
}

// This runner's share of `all`: with --shard K/N or a CI runner's shard variables, the scenarios
// assign_shards() gives this shard (said on stdout, with where the shard came from); otherwise all.
std::vector<fs::path> this_shard(const std::vector<fs::path>& all, const cli::ParsedOptions& options) {
  std::optional<std::size_t> total;
  if (options.has("shard-total")) {
    const long long n = options.get_integer("shard-total");
    if (n < 1 || n > 100000) throw cli::UsageError("hilbench suite: --shard-total: expected 1..100000");
    total = static_cast<std::size_t>(n);
  }
  std::optional<scenario::ShardChoice> choice;
  if (options.has("shard")) {
    choice = scenario::parse_shard(options.get("shard"));
  } else {
    choice = scenario::shard_from_environment(
        [](const std::string& name) -> std::optional<std::string> {
          const char* v = std::getenv(name.c_str());
          return v ? std::optional<std::string>(v) : std::nullopt;
        },
        total);
  }
  if (!choice) return all;
  if (!choice->status_file.empty()) std::ofstream(choice->status_file).flush();  // Bazel: "sharding understood"
  const scenario::Durations durations =
      options.has("durations") ? scenario::read_durations(options.get("durations")) : scenario::Durations{};
  std::vector<std::string> names;
  for (const auto& f : all) names.push_back(f.stem().string());
  const auto shard = scenario::assign_shards(names, choice->count, durations);
  std::vector<fs::path> mine;
  std::size_t timed = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (shard[i] != choice->index) continue;
    mine.push_back(all[i]);
    if (durations.contains(names[i])) ++timed;
  }
  std::printf("shard %zu/%zu (from %s): %zu of %zu scenarios%s\n", choice->index + 1, choice->count,
              choice->source.c_str(), mine.size(), all.size(),
              options.has("durations") ? (", " + std::to_string(timed) + " balanced by past durations, the rest by name hash").c_str()
                                       : ", split by name hash (no --durations)");
  std::fflush(stdout);
  return mine;
}

// The scenarios whose tags match: with --tag, those with at least one of the tags given; then without
// those with a tag given to --exclude-tag. A file that does not load is kept: its run reports why.
std::vector<fs::path> select_by_tags(const std::vector<fs::path>& files, const cli::ParsedOptions& options) {
  const auto wanted = options.all("tag"), excluded = options.all("exclude-tag");
  if (wanted.empty() && excluded.empty()) return files;
  const auto has_any = [](const std::vector<std::string>& tags, const std::vector<std::string>& of) {
    return std::any_of(of.begin(), of.end(), [&](const std::string& t) { return std::find(tags.begin(), tags.end(), t) != tags.end(); });
  };
  std::vector<fs::path> out;
  for (const auto& f : files) {
    std::vector<std::string> tags;
    try {
      tags = scenario::load_scenario(f).tags;
    } catch (const std::exception&) {
      out.push_back(f);
      continue;
    }
    if (!wanted.empty() && !has_any(tags, wanted)) continue;
    if (has_any(tags, excluded)) continue;
    out.push_back(f);
  }
  std::printf("tags: %zu of %zu scenarios selected\n", out.size(), files.size());
  return out;
}

struct Planned {
  fs::path file;
  int repeat = 1;  // 1..--repeat
};

int run_suite(const cli::ParsedOptions& options) {
  if (options.positional().empty()) throw cli::UsageError("hilbench suite: expected scenario folders or files");
  if (options.has("shard-total") && options.has("shard")) {
    throw cli::UsageError("hilbench suite: --shard-total is the count for JOB_COMPLETION_INDEX; --shard K/N has its own");
  }
  const auto files = this_shard(select_by_tags(collect(options.positional()), options), options);
  const long long jobs = options.has("j") ? options.get_integer("j") : 1;
  if (jobs < 1 || jobs > 64) throw cli::UsageError("hilbench suite: -j: expected 1..64");
  const long long repeats = options.has("repeat") ? options.get_integer("repeat") : 1;
  if (repeats < 1 || repeats > 10000) throw cli::UsageError("hilbench suite: --repeat: expected 1..10000");
  const fs::path out = options.has("out") ? fs::path(options.get("out")) : fs::path("runs");
  fs::create_directories(out);
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const bool terminal = ::isatty(STDOUT_FILENO) == 1;

  // Every scenario once per repeat, repeat by repeat (a flaky one is then tried at different moments).
  std::vector<Planned> plan;
  for (int k = 1; k <= repeats; ++k) {
    for (const auto& f : files) plan.push_back({f, k});
  }
  std::map<pid_t, Job> running;
  std::vector<scenario::JunitCase> cases(plan.size());
  std::map<pid_t, std::size_t> index_of;
  std::map<std::string, std::pair<double, int>> seconds_of;  // stem: summed seconds, runs
  std::map<std::string, int> passes_of;
  std::size_t next = 0, done = 0, failures = 0;
  const auto begin = std::chrono::steady_clock::now();
  const auto progress = [&] {
    if (!terminal) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    const double eta = done == 0 ? 0.0 : elapsed / static_cast<double>(done) * static_cast<double>(plan.size() - done);
    std::printf("\r\033[K[%zu/%zu] %zu failed, %zu running, ETA %.0f s", done, plan.size(), failures, running.size(), eta);
    std::fflush(stdout);
  };
  while (done < plan.size()) {  // (an empty shard runs nothing and passes)
    while (running.size() < static_cast<std::size_t>(jobs) && next < plan.size()) {
      const Planned& p = plan[next];
      const fs::path dir = repeats == 1 ? out / p.file.stem() : out / p.file.stem() / ("repeat-" + std::to_string(p.repeat));
      Job job{p.file, dir, p.file.stem().string(), std::chrono::steady_clock::now()};
      fs::create_directories(job.dir);
      std::vector<std::string> args{self, "run", job.file.string(), "--out", job.dir.string()};
      if (options.has("seed")) args.insert(args.end(), {"--seed", options.get("seed")});
      if (options.has("no-plot")) args.emplace_back("--no-plot");
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      const std::string log = (job.dir / "run.log").string();
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
      pid_t pid = -1;
      const int rc = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      if (rc != 0) throw std::runtime_error("cannot start " + self);
      index_of[pid] = next;
      running.emplace(pid, std::move(job));
      ++next;
      progress();
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed");
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.started).count();
    auto& [sum, runs] = seconds_of[it->second.name];
    sum += seconds;
    ++runs;
    scenario::JunitCase c = collect_result(it->second, code, seconds);
    const int repeat = plan[index_of[pid]].repeat;
    if (repeats > 1) c.name += " #" + std::to_string(repeat);
    ++done;
    if (c.outcome != scenario::JunitCase::Outcome::pass) ++failures;
    else ++passes_of[it->second.name];
    const char* word = c.outcome == scenario::JunitCase::Outcome::pass ? "PASS" : c.outcome == scenario::JunitCase::Outcome::fail ? "FAIL" : "ERROR";
    if (terminal) std::printf("\r\033[K");
    std::printf("%s %s (%.2f s)%s%s\n", word, c.name.c_str(), seconds, c.message.empty() ? "" : ": ", c.message.c_str());
    cases[index_of[pid]] = std::move(c);
    running.erase(it);
    progress();
  }
  if (terminal) std::printf("\r\033[K");
  if (repeats > 1) {
    // Flaky hunting: each scenario's passes out of its repeats; the mixed ones named.
    std::size_t flaky = 0;
    for (const auto& f : files) {
      const std::string stem = f.stem().string();
      const int passes = passes_of[stem];
      if (passes != 0 && passes != repeats) {
        ++flaky;
        std::printf("FLAKY %s: passed %d of %lld\n", stem.c_str(), passes, repeats);
      }
    }
    std::printf("repeat: %lld runs of each of %zu scenarios; %zu flaky (some passed, some not)\n", repeats, files.size(), flaky);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf("suite: %zu %s, %zu passed, %zu failed or errored, %.2f s (-j %lld); outputs in %s\n", plan.size(),
              repeats == 1 ? "scenarios" : "runs", plan.size() - failures, failures, total, jobs, out.string().c_str());
  if (options.has("junit")) scenario::write_junit(options.get("junit"), "hilbench", cases);
  if (options.has("durations-out")) {
    // Merged into what the file holds, so one file can gather every shard's and every run's times.
    const std::string file = options.get("durations-out");
    scenario::Durations all = fs::exists(file) ? scenario::read_durations(file) : scenario::Durations{};
    for (const auto& [stem, sum_runs] : seconds_of) all[stem] = sum_runs.first / sum_runs.second;
    scenario::write_durations(file, all);
  }
  return failures == 0 ? 0 : 1;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "suite",
    .summary = "run many scenarios N at a time (one 'hilbench run' process each), JUnit report; exit 0 if all pass",
    .positional = "DIR|FILE.json...",
    .alternatives = {{"shard", "shard-total"}},
    .description =
        "Each folder contributes its own *.json files (not its subfolders: fixtures/scenarios/failing/ holds the\n"
        "failing-on-purpose example). Each scenario runs as 'hilbench run FILE --out DIR/STEM' with its output\n"
        "in DIR/STEM/run.log. On a terminal a progress line shows done/total, failures and ETA; otherwise one\n"
        "plain line per finished scenario. Exit 0 only if every scenario passed.\n"
        "Shards: --shard K/N runs the K-th of N disjoint shares (1-based); without it the share is taken from\n"
        "CI_NODE_INDEX/CI_NODE_TOTAL (GitLab), JOB_COMPLETION_INDEX with --shard-total or HILBENCH_SHARDS\n"
        "(Kubernetes), SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT (Slurm) or TEST_SHARD_INDEX/TEST_TOTAL_SHARDS\n"
        "(Bazel, which also gets TEST_SHARD_STATUS_FILE). --durations FILE balances the shards by past run\n"
        "times (longest first); scenarios it lacks are split by a hash of their name. --durations-out FILE\n"
        "merges this run's times into FILE. --tag / --exclude-tag select by the scenarios' \"tags\"; --repeat N\n"
        "runs each N times, repeat by repeat, reports every run and names the flaky.",
    .options = {{"j", "N", "scenarios run at the same time", "1"},
                {"junit", "FILE", "JUnit XML with one testcase per scenario", ""},
                {"out", "DIR", "output folder (default runs)", ""},
                {"seed", "N", "seed passed to every run", ""},
                {"no-plot", "", "do not draw plots", ""},
                {"shard", "K/N", "run only the K-th of N shards (1-based)", ""},
                {"shard-total", "N", "the shard count for JOB_COMPLETION_INDEX (Kubernetes Indexed Job)", ""},
                {"durations", "FILE", "past run times (JSON, from --durations-out) to balance the shards", ""},
                {"durations-out", "FILE", "merge this run's times into FILE (the mean over --repeat)", ""},
                {"repeat", "N", "run every scenario N times (flaky hunting: each run reported, the mixed named)", "1"},
                {"tag", "TAG", "only scenarios with this tag (repeatable: any of them)", "", true},
                {"exclude-tag", "TAG", "leave out scenarios with this tag", "", true}},
    .max_positional = 1000,
    .run = run_suite,
});

}  // namespace
}  // namespace hilbench
