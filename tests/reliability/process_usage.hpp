#pragma once
// What a running process holds, read from /proc/PID (Linux): resident memory, open file descriptors,
// threads. The reliability tests compare these before and after a fault; bench_soak prints them each
// minute.
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace hilbench::test {

// Whether a process's RSS says what it holds. Under AddressSanitizer (the sanitizer build, whose server
// is built the same way) freed memory stays quarantined, 256 MB by default, and its shadow with it, so
// RSS rises with churn rather than with what is kept; the tests compare RSS only without it (their
// counts and bounded queues are checked in both builds).
#if defined(HILBENCH_ASAN)
inline constexpr bool kRssTracksHeldMemory = false;
#else
inline constexpr bool kRssTracksHeldMemory = true;
#endif

struct ProcessUsage {
  std::int64_t rss_kb = -1;  // VmRSS
  int fds = -1;              // entries of /proc/PID/fd
  int threads = -1;          // Threads
};

// A "Key:   value kB" field of /proc/PID/status; -1 if absent (the process is gone).
inline std::int64_t proc_status_field(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0) return std::stoll(line.substr(key.size() + 1));
  }
  return -1;
}

inline int open_fd_count(pid_t pid) {
  std::error_code ec;
  int n = 0;
  for (std::filesystem::directory_iterator it("/proc/" + std::to_string(pid) + "/fd", ec), end; !ec && it != end; it.increment(ec)) ++n;
  return ec ? -1 : n;
}

inline ProcessUsage process_usage(pid_t pid) {
  return {proc_status_field(pid, "VmRSS"), open_fd_count(pid), static_cast<int>(proc_status_field(pid, "Threads"))};
}

// The 1-minute load average of the machine (/proc/loadavg's first field), for the benchmark's context.
inline double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  in >> load;
  return load;
}

}  // namespace hilbench::test
