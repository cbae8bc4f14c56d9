#pragma once
// A real `hilbench serve` child process for tests: started with arguments, waited on until its ready
// line, stopped with a signal (SIGKILL as a last resort in the destructor, so no test leaks a server).
#include <sys/types.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hilbench::test {

class ServeProcess {
 public:
  explicit ServeProcess(const std::vector<std::string>& args, double ready_timeout_s = 20.0);
  // `hilbench lab ARGS`: waits for "ready lab ..." after the "seat NAME WHERE (...)" lines; link(),
  // slave() and final_stats() are then those of seat `seat`.
  static ServeProcess lab(const std::vector<std::string>& args, const std::string& seat, double ready_timeout_s = 20.0);
  ServeProcess(ServeProcess&& other) noexcept;
  // Another subcommand that prints the same "ready LINK -> SLAVE (...)" line (`hilbench tap`).
  ServeProcess(const std::string& subcommand, const std::vector<std::string>& args, double ready_timeout_s = 20.0);
  ~ServeProcess();
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  [[nodiscard]] const std::string& ready_line() const { return ready_; }
  [[nodiscard]] const std::string& link() const { return link_; }    // first word after "ready"
  [[nodiscard]] const std::string& slave() const { return slave_; }  // after "->"
  // Sends `signal`, waits for exit; returns the exit code (-1 on a signal death) and keeps the output.
  int stop(int signal = 15, double timeout_s = 20.0);
  [[nodiscard]] const std::string& output() const { return out_; }   // stdout after the ready line
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] const std::string& errors() const { return err_; }
  // The JSON of the "stopped {...}" line printed at exit (after stop()).
  [[nodiscard]] nlohmann::json final_stats() const;
  // A lab's own ready line ("ready lab N seats ..."; ready_line() is then the seat's, serve-like).
  [[nodiscard]] const std::string& lab_ready_line() const { return lab_ready_; }
  // A lab's "seat ..." lines, in order.
  [[nodiscard]] const std::vector<std::string>& seat_lines() const { return seat_lines_; }

 private:
  ServeProcess() = default;
  void spawn(const std::string& subcommand, const std::vector<std::string>& args);
  void wait_ready(double timeout_s, bool lab);
  void drain(double timeout_s, bool until_exit);
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  std::string ready_, link_, slave_, out_, err_, pending_;
  std::string lab_ready_;
  std::string seat_;  // a lab's seat whose link and counters this stands for; "" for serve
  std::vector<std::string> seat_lines_;
  bool exited_ = false;
  int exit_code_ = -1;
};

}  // namespace hilbench::test
