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
#include <map>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "scenario/junit_writer.hpp"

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

int run_suite(const cli::ParsedOptions& options) {
  if (options.positional().empty()) throw cli::UsageError("hilbench suite: expected scenario folders or files");
  const auto files = collect(options.positional());
  const long long jobs = options.has("j") ? options.get_integer("j") : 1;
  if (jobs < 1 || jobs > 64) throw cli::UsageError("hilbench suite: -j: expected 1..64");
  const fs::path out = options.has("out") ? fs::path(options.get("out")) : fs::path("runs");
  fs::create_directories(out);
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const bool terminal = ::isatty(STDOUT_FILENO) == 1;

  std::map<pid_t, Job> running;
  std::vector<scenario::JunitCase> cases(files.size());
  std::map<pid_t, std::size_t> index_of;
  std::size_t next = 0, done = 0, failures = 0;
  const auto begin = std::chrono::steady_clock::now();
  const auto progress = [&] {
    if (!terminal) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    const double eta = done == 0 ? 0.0 : elapsed / static_cast<double>(done) * static_cast<double>(files.size() - done);
    std::printf("\r\033[K[%zu/%zu] %zu failed, %zu running, ETA %.0f s", done, files.size(), failures, running.size(), eta);
    std::fflush(stdout);
  };
  while (done < files.size()) {
    while (running.size() < static_cast<std::size_t>(jobs) && next < files.size()) {
      Job job{files[next], out / files[next].stem(), files[next].stem().string(), std::chrono::steady_clock::now()};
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
    scenario::JunitCase c = collect_result(it->second, code, seconds);
    ++done;
    if (c.outcome != scenario::JunitCase::Outcome::pass) ++failures;
    const char* word = c.outcome == scenario::JunitCase::Outcome::pass ? "PASS" : c.outcome == scenario::JunitCase::Outcome::fail ? "FAIL" : "ERROR";
    if (terminal) std::printf("\r\033[K");
    std::printf("%s %s (%.2f s)%s%s\n", word, c.name.c_str(), seconds, c.message.empty() ? "" : ": ", c.message.c_str());
    cases[index_of[pid]] = std::move(c);
    running.erase(it);
    progress();
  }
  if (terminal) std::printf("\r\033[K");
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf("suite: %zu scenarios, %zu passed, %zu failed or errored, %.2f s (-j %lld); outputs in %s\n", files.size(),
              files.size() - failures, failures, total, jobs, out.string().c_str());
  if (options.has("junit")) scenario::write_junit(options.get("junit"), "hilbench", cases);
  return failures == 0 ? 0 : 1;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "suite",
    .summary = "run many scenarios N at a time (one 'hilbench run' process each), JUnit report; exit 0 if all pass",
    .positional = "DIR|FILE.json...",
    .description =
        "Each folder contributes its own *.json files (not its subfolders: fixtures/scenarios/failing/ holds the\n"
        "failing-on-purpose example). Each scenario runs as 'hilbench run FILE --out DIR/STEM' with its output\n"
        "in DIR/STEM/run.log. On a terminal a progress line shows done/total, failures and ETA; otherwise one\n"
        "plain line per finished scenario. Exit 0 only if every scenario passed.",
    .options = {{"j", "N", "scenarios run at the same time", "1"},
                {"junit", "FILE", "JUnit XML with one testcase per scenario", ""},
                {"out", "DIR", "output folder (default runs)", ""},
                {"seed", "N", "seed passed to every run", ""},
                {"no-plot", "", "do not draw plots", ""}},
    .max_positional = 1000,
    .run = run_suite,
});

}  // namespace
}  // namespace hilbench
