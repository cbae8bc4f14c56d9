#pragma once
// A real `hilbench replay` (or other dashboard-serving subcommand, e.g. `lab`) child for tests: started,
// waited on until its ready line, SIGTERM (then SIGKILL as a last resort) when the test ends.
#include <sys/types.h>

#include <string>
#include <vector>

namespace hilbench::test {

class ReplayProcess {
 public:
  // The ready line is the first line starting with `ready_prefix` ("" = the first line); a lab prints
  // its seat lines before it, kept in before_ready().
  explicit ReplayProcess(const std::vector<std::string>& args, double ready_timeout_s = 20.0,
                         std::string subcommand = "replay", std::string ready_prefix = "");
  ~ReplayProcess();
  ReplayProcess(const ReplayProcess&) = delete;
  ReplayProcess& operator=(const ReplayProcess&) = delete;
  [[nodiscard]] const std::string& ready_line() const { return ready_; }
  [[nodiscard]] const std::vector<std::string>& before_ready() const { return before_; }
  // SIGTERM, wait; the exit code and everything printed after the ready line.
  int stop(std::string* output = nullptr);

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string ready_, rest_;
  std::vector<std::string> before_;
  bool exited_ = false;
  int exit_code_ = -1;
};

}  // namespace hilbench::test
