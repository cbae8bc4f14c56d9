#include "serve_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>

#include "run_process.hpp"

extern char** environ;

namespace hilbench::test {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

ServeProcess::ServeProcess(const std::vector<std::string>& args, double ready_timeout_s) {
  spawn("serve", args);
  wait_ready(ready_timeout_s, false);
}

ServeProcess::ServeProcess(const std::string& subcommand, const std::vector<std::string>& args, double ready_timeout_s) {
  spawn(subcommand, args);
  wait_ready(ready_timeout_s, false);
}

ServeProcess ServeProcess::lab(const std::vector<std::string>& args, const std::string& seat, double ready_timeout_s) {
  ServeProcess p;
  p.seat_ = seat;
  p.spawn("lab", args);
  p.wait_ready(ready_timeout_s, true);
  return p;
}

ServeProcess::ServeProcess(ServeProcess&& o) noexcept
    : pid_(o.pid_),
      out_fd_(o.out_fd_),
      err_fd_(o.err_fd_),
      ready_(std::move(o.ready_)),
      link_(std::move(o.link_)),
      slave_(std::move(o.slave_)),
      out_(std::move(o.out_)),
      err_(std::move(o.err_)),
      pending_(std::move(o.pending_)),
      lab_ready_(std::move(o.lab_ready_)),
      seat_(std::move(o.seat_)),
      seat_lines_(std::move(o.seat_lines_)),
      exited_(o.exited_),
      exit_code_(o.exit_code_) {
  o.pid_ = -1;
  o.out_fd_ = o.err_fd_ = -1;
  o.exited_ = true;
}

void ServeProcess::spawn(const std::string& subcommand, const std::vector<std::string>& args) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<std::string> argv{hilbench_binary(), subcommand};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  const int rc = posix_spawn(&pid_, raw[0], &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  out_fd_ = out_pipe[0];
  err_fd_ = err_pipe[0];
  if (rc != 0) throw std::runtime_error("cannot spawn hilbench " + subcommand);
  fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  fcntl(err_fd_, F_SETFL, O_NONBLOCK);
}

void ServeProcess::wait_ready(double ready_timeout_s, bool lab) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto fail = [&](const std::string& why) {
    if (!exited_) {  // the destructor does not run for a constructor that throws: reap the child here
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      exited_ = true;
    }
    throw std::runtime_error(why);
  };
  std::string where;  // "LINK -> SLAVE (plant, baud)..." of serve's ready line or the lab seat's line
  while (ready_.empty()) {
    drain(0.05, false);
    for (auto nl = pending_.find('\n'); nl != std::string::npos; nl = pending_.find('\n')) {
      const std::string line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      if (!lab) {
        ready_ = line;
        if (line.rfind("ready ", 0) == 0) where = line.substr(6);
        break;
      }
      if (line.rfind("seat ", 0) == 0) {
        seat_lines_.push_back(line);
        const std::string rest = line.substr(5);
        if (rest.rfind(seat_ + " ", 0) == 0) where = rest.substr(seat_.size() + 1);
      } else if (line.rfind("ready lab ", 0) == 0) {
        lab_ready_ = line;
        // The seat's own ready line, as serve would have printed it for this device.
        ready_ = "ready " + (where.empty() ? std::string("?") : where);
        break;
      }
    }
    if (ready_.empty() && (exited_ || seconds_since(t0) > ready_timeout_s)) {
      fail("hilbench did not print its ready line; stderr: " + err_ + " stdout: " + pending_);
    }
  }
  // "LINK -> SLAVE (plant, baud)"
  const auto arrow = where.find(" -> ");
  if (arrow == std::string::npos) fail("bad ready line: " + ready_ + (lab ? " (no pty seat '" + seat_ + "')" : ""));
  link_ = where.substr(0, arrow);
  const auto paren = where.find(" (", arrow);
  slave_ = where.substr(arrow + 4, paren - arrow - 4);
}

ServeProcess::~ServeProcess() {
  if (!exited_ && pid_ > 0) {
    kill(pid_, SIGTERM);
    drain(5.0, true);
    if (!exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

void ServeProcess::drain(double timeout_s, bool until_exit) {
  const auto t0 = std::chrono::steady_clock::now();
  char buffer[4096];
  while (true) {
    pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
    poll(fds, 2, 20);
    for (int i = 0; i < 2; ++i) {
      while (true) {
        const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
        if (n <= 0) break;
        (i == 0 ? pending_ : err_).append(buffer, static_cast<std::size_t>(n));
      }
    }
    if (!exited_) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
    }
    if (exited_ && until_exit) {
      // collect what is left in the pipes
      for (int fd : {out_fd_, err_fd_}) {
        ssize_t n;
        while ((n = read(fd, buffer, sizeof buffer)) > 0) (fd == out_fd_ ? pending_ : err_).append(buffer, static_cast<std::size_t>(n));
      }
      break;
    }
    if (!until_exit && (pending_.find('\n') != std::string::npos || exited_)) break;
    if (seconds_since(t0) > timeout_s) break;
  }
  if (until_exit) {
    out_ += pending_;
    pending_.clear();
  }
}

int ServeProcess::stop(int signal, double timeout_s) {
  if (!exited_) {
    kill(pid_, signal);
    drain(timeout_s, true);
  }
  return exited_ ? exit_code_ : -2;
}

nlohmann::json ServeProcess::final_stats() const {
  const auto at = out_.rfind("stopped ");
  if (at == std::string::npos) return nullptr;
  const auto end = out_.find('\n', at);
  nlohmann::json j = nlohmann::json::parse(out_.substr(at + 8, end == std::string::npos ? std::string::npos : end - at - 8));
  // A lab's: the seat's own counters (what serve would have printed for it).
  if (!seat_.empty() && j.contains("seats") && j.at("seats").contains(seat_)) return j.at("seats").at(seat_);
  return j;
}

}  // namespace hilbench::test
