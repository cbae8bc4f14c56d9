#pragma once
// A real `hilbench replay` child for tests: started, waited on until its ready line, SIGTERM (then
// SIGKILL as a last resort) when the test ends.
#include <sys/types.h>

#include <string>
#include <vector>

namespace hilbench::test {

class ReplayProcess {
 public:
  explicit ReplayProcess(const std::vector<std::string>& args, double ready_timeout_s = 20.0);
  ~ReplayProcess();
  ReplayProcess(const ReplayProcess&) = delete;
  ReplayProcess& operator=(const ReplayProcess&) = delete;
  [[nodiscard]] const std::string& ready_line() const { return ready_; }
  // SIGTERM, wait; the exit code and everything printed after the ready line.
  int stop(std::string* output = nullptr);

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string ready_, rest_;
  bool exited_ = false;
  int exit_code_ = -1;
};

}  // namespace hilbench::test
