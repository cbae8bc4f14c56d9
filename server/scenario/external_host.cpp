// An external host: a program of the user's (the Python client, a MATLAB script, firmware through socat)
// started as a child process on a real pty served by this process's session in lockstep, exactly what
// `hilbench serve --clock lockstep --ts PERIOD` serves. argv placeholders: {link} (the pty symlink),
// {ts} (the period), {duration_s}, {samples} (duration / period), {out} (the output folder), {root} (the
// source tree), {python} (/usr/bin/python3, Debian's interpreter with pyserial). The child's stdout and
// stderr go to OUT/host.log. A sample is taken each time the MCU has answered a new command; the run
// ends at duration_s, after which the host may finish on its own for a few seconds (then SIGTERM).
#include <fcntl.h>
#include <cstring>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include <boost/asio/steady_timer.hpp>
#include <functional>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "scenario_host.hpp"
#include "scenario_runner.hpp"

extern char** environ;

namespace hilbench::scenario {

namespace {

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

std::string tail(const std::filesystem::path& file, std::size_t max_bytes = 1500) {
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.size() > max_bytes ? "..." + text.substr(text.size() - max_bytes) : text;
}

// A scratch folder for the link and log when the run writes no outputs.
struct ScratchDir {
  std::filesystem::path path;
  bool owned = false;
  ~ScratchDir() {
    std::error_code ignored;
    if (owned) std::filesystem::remove_all(path, ignored);
  }
};

class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::filesystem::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start the host '" + argv[0] + "': " + std::strerror(rc));
  }
  ~Child() { terminate(); }
  [[nodiscard]] pid_t pid() const { return pid_; }
  // The exit code once it has ended (128 + signal for a signal), polled without blocking.
  std::optional<int> poll() {
    if (status_) return status_;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return status_;
  }
  void terminate() {
    if (poll()) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100 && !poll(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!poll()) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      status_ = 128 + SIGKILL;
    }
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

class ExternalHost final : public ScenarioHost {
 public:
  ExternalHost(const Scenario& scenario, const ProtocolSpec&) {
    const std::string cw = scenario.file.string() + ": controller";
    reject_unknown_keys(scenario.controller, {"type", "period_s", "argv", "timeout_s"}, cw);
    const auto it = scenario.controller.find("argv");
    if (it == scenario.controller.end() || !it->is_array() || it->empty()) throw ConfigError(cw + ".argv: expected a non-empty array of strings");
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_string()) throw ConfigError(cw + ".argv[" + std::to_string(i) + "]: expected a string");
      argv_.push_back((*it)[i].get<std::string>());
    }
    timeout_s_ = finite_or(scenario.controller, "timeout_s", timeout_s_, cw);
  }

  [[nodiscard]] std::vector<std::string> counter_names() const override { return {"host_exit_code"}; }
  void add_counters(std::map<std::string, double>& out) const override {
    out["host_exit_code"] = exit_code_ ? *exit_code_ : std::numeric_limits<double>::quiet_NaN();
  }
  void run(RunServices& services, RunResult& result) override;

 private:
  std::vector<std::string> argv_;
  double timeout_s_ = 120.0;
  std::optional<int> exit_code_;
};

}  // namespace

void ExternalHost::run(RunServices& services, RunResult& result) {
  const Scenario& scenario = services.scenario();
  const ProtocolSpec& protocol = services.protocol();
  ScratchDir scratch;
  if (services.out_dir().empty()) {
    char tmpl[] = "/tmp/hilbench-run-XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) throw std::runtime_error("cannot create a scratch folder in /tmp");
    scratch.path = tmpl;
    scratch.owned = true;
  } else {
    scratch.path = services.out_dir();
  }
  ServeOptions o = services.serve_options();
  o.link = (scratch.path / "host.tty").string();
  ServeSession& session = services.start_session(o, nullptr);
  boost::asio::io_context& io = services.io();

  std::ostringstream ts;
  ts.precision(12);
  ts << scenario.period_s;
  std::ostringstream duration;
  duration.precision(12);
  duration << scenario.duration_s;
  const auto samples = static_cast<long long>(std::llround(scenario.duration_s / scenario.period_s));
  std::vector<std::string> argv;
  for (const auto& a : argv_) {
    std::string s = replace_all(a, "{link}", o.link);
    s = replace_all(s, "{ts}", ts.str());
    s = replace_all(s, "{duration_s}", duration.str());
    s = replace_all(s, "{samples}", std::to_string(samples));
    s = replace_all(s, "{out}", scratch.path.string());
    s = replace_all(s, "{root}", HILBENCH_SOURCE_DIR);
    s = replace_all(s, "{python}", "/usr/bin/python3");
    argv.push_back(std::move(s));
  }
  const std::filesystem::path log = scratch.path / "host.log";
  Child child(argv, log);

  PacketBuffer telemetry(protocol.telemetry);
  PacketBuffer command(protocol.command);
  const auto begin = std::chrono::steady_clock::now();
  const auto deadline = begin + std::chrono::duration<double>(timeout_s_);
  // The open is handled once the host has settled in open() (ServeSession::on_opened: pyserial flushes
  // its input at the end of open(), which would lose an instant lockstep banner).
  std::chrono::steady_clock::time_point loop_start{};
  bool booted = false;
  std::uint64_t seen_commands = 0;
  const double end_t = static_cast<double>(samples) * scenario.period_s;
  double t = -1.0;
  const auto host_failed = [&](const std::string& what) {
    return std::runtime_error("the host " + what + "; its output (" + log.string() + "):\n" + tail(log));
  };
  // A ticking timer wakes run_one() so that a host that exits or hangs is noticed; run_one() itself
  // returns as soon as the host's bytes have been handled (run_one_for() cost ~1 ms per command here).
  boost::asio::steady_timer tick(io);
  std::function<void(const boost::system::error_code&)> rearm = [&](const boost::system::error_code& ec) {
    if (ec) return;
    tick.expires_after(std::chrono::milliseconds(20));
    tick.async_wait(rearm);
  };
  rearm({});
  while (t + 1e-9 < end_t) {
    if (std::chrono::steady_clock::now() > deadline) throw host_failed("did not finish within controller.timeout_s " + std::to_string(timeout_s_) + " s");
    io.run_one();
    if (const auto code = child.poll()) {
      exit_code_ = code;
      io.poll();  // its last command, if it wrote one before exiting
    }
    const McuEngine& engine = session.engine();
    if (!booted) {
      if (session.packets_sent() == 0) {
        if (exit_code_) throw host_failed("exited with code " + std::to_string(*exit_code_) + " before opening the port");
        continue;
      }
      booted = true;
      loop_start = std::chrono::steady_clock::now();
      seen_commands = engine.counters().commands;
      services.begin_at_zero();
      telemetry.assign(engine.last_telemetry());
      services.record_row(0.0, &telemetry, nullptr);
      t = 0.0;
      services.fire_events(0.0, result);
      continue;
    }
    const std::uint64_t commands = engine.counters().commands;
    if (commands != seen_commands) {
      const double k = static_cast<double>(commands - seen_commands) + std::round(t / scenario.period_s);
      seen_commands = commands;
      t = k * scenario.period_s;
      const auto last = engine.last_command();
      const bool sent = last.size() == command.size();
      if (sent) command.assign(last);
      const bool have = engine.last_telemetry().size() == telemetry.size();
      if (have) telemetry.assign(engine.last_telemetry());
      services.record_row(t, have ? &telemetry : nullptr, sent ? &command : nullptr);
      services.fire_events(t, result);
      continue;
    }
    if (exit_code_) {
      throw host_failed("exited with code " + std::to_string(*exit_code_) + " at t = " + std::to_string(t) + " s, before the run's end (" +
                        duration.str() + " s)");
    }
  }
  result.loop_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  tick.cancel();
  // The host may finish by itself (a last motor-off command, its summary); it is served meanwhile.
  const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!child.poll() && std::chrono::steady_clock::now() < grace) io.run_one_for(std::chrono::milliseconds(20));
  child.terminate();
  exit_code_ = child.poll();
}

std::unique_ptr<ScenarioHost> make_external_host(const Scenario& scenario, const ProtocolSpec& protocol) {
  return std::make_unique<ExternalHost>(scenario, protocol);
}

}  // namespace hilbench::scenario
