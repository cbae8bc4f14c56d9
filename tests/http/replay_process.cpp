#include "replay_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>

#include "support/run_process.hpp"

extern char** environ;

namespace hilbench::test {

ReplayProcess::ReplayProcess(const std::vector<std::string>& args, double ready_timeout_s, std::string subcommand,
                             std::string ready_prefix) {
  int out_pipe[2];
  if (pipe(out_pipe) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  posix_spawn_file_actions_addclose(&actions, out_pipe[1]);
  std::vector<std::string> argv{hilbench_binary(), subcommand};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  const int rc = posix_spawn(&pid_, raw[0], &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  out_fd_ = out_pipe[0];
  if (rc != 0) throw std::runtime_error("cannot spawn hilbench replay");
  const auto t0 = std::chrono::steady_clock::now();
  std::string buffer;
  while (true) {
    pollfd p{out_fd_, POLLIN, 0};
    poll(&p, 1, 50);
    char chunk[4096];
    const ssize_t n = read(out_fd_, chunk, sizeof chunk);
    if (n > 0) buffer.append(chunk, static_cast<std::size_t>(n));
    bool ready = false;
    for (auto nl = buffer.find('\n'); nl != std::string::npos && !ready; nl = buffer.find('\n')) {
      std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      if (line.rfind(ready_prefix, 0) == 0) {
        ready_ = std::move(line);
        rest_ = buffer;
        ready = true;
      } else {
        before_.push_back(std::move(line));
      }
    }
    if (ready) break;
    int status = 0;
    if (n == 0 || waitpid(pid_, &status, WNOHANG) == pid_ ||
        std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(ready_timeout_s)) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      exited_ = true;
      close(out_fd_);
      throw std::runtime_error("hilbench " + subcommand + " did not print its ready line: " + buffer);
    }
  }
}

int ReplayProcess::stop(std::string* output) {
  if (!exited_) {
    kill(pid_, SIGTERM);
    char chunk[4096];
    ssize_t n;
    while ((n = read(out_fd_, chunk, sizeof chunk)) != 0) {  // blocking until the child closes stdout
      if (n > 0) rest_.append(chunk, static_cast<std::size_t>(n));
      if (n < 0 && errno != EINTR) break;
    }
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  if (output) *output = rest_;
  return exit_code_;
}

ReplayProcess::~ReplayProcess() {
  if (!exited_) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (out_fd_ >= 0) close(out_fd_);
}

}  // namespace hilbench::test
