#pragma once
// Runs a child process to completion, capturing stdout and stderr (tests of the real binary).
#include <string>
#include <vector>

namespace hilbench::test {

struct ProcessResult {
  int exit_code = -1;  // -1 if killed by a signal
  std::string out;
  std::string err;
};

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& stdin_text = {});
// The hilbench binary under test, with arguments.
ProcessResult run_hilbench(const std::vector<std::string>& args);
std::string hilbench_binary();
std::string source_dir();

}  // namespace hilbench::test
