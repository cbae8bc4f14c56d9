#include "gdb_stub.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <set>
#include <cstdlib>
#include <stdexcept>

#include "core/config_error.hpp"
#include "simavr.hpp"

namespace hilbench {

namespace {

std::set<int> open_descriptors() {
  std::set<int> fds;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (const dirent* e = readdir(d)) {
      if (e->d_name[0] != '.') fds.insert(std::atoi(e->d_name));
    }
    closedir(d);
  }
  return fds;
}

// Owns a descriptor until released.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// simavr prints "avr_gdb_init listening on port N" on stdout, where our first line must be the ready
// line: stdout is pointed at /dev/null for the call.
class QuietStdout {
 public:
  QuietStdout() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStdout() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};

// simavr's stub (avr_callback_run_gdb) polls its socket with select() before every instruction: ~15x
// slower than the firmware runs without it (measured: tests/firmware/bench_firmware.py). The polling
// is what needs no per-instruction speed (a debugger's Ctrl-C or commands while running), the
// breakpoint check is what does. So while the MCU runs, the stub's own step (network + breakpoints) is
// taken once per kPollCycles, and at every instruction whose address holds a breakpoint; the others run
// on simavr's plain step. The breakpoint table is read from simavr 1.6's avr_gdb_t (sim_gdb.c, not in
// its headers), mirrored below and checked against the live stub before it is relied on; a simavr whose
// layout differs keeps its own per-instruction polling (correct, slower).
constexpr std::uint32_t kWatchLimit = 32;  // sim_gdb.c WATCH_LIMIT
struct SimavrWatchpoints {
  std::uint32_t len;
  struct {
    std::uint32_t addr, size, kind;
  } points[kWatchLimit];
};
struct SimavrGdb {
  avr_t* avr;
  int listen;
  int s;
  SimavrWatchpoints breakpoints, watchpoints;
};
constexpr std::uint64_t kPollCycles = 16'000;  // 1 ms at 16 MHz: Ctrl-C and an attach are seen within it
std::uint64_t next_poll_cycle = 0;             // one simulated AVR per process

bool at_breakpoint(const SimavrGdb& g, std::uint32_t pc) {
  for (std::uint32_t i = 0; i < g.breakpoints.len && i < kWatchLimit; ++i) {
    if (g.breakpoints.points[i].addr == pc) return true;
  }
  return false;
}

void run_polling_gdb(avr_t* avr) {
  const auto* g = reinterpret_cast<const SimavrGdb*>(avr->gdb);
  const std::uint64_t cycle = avr->cycle;
  const bool due = cycle >= next_poll_cycle || cycle + kPollCycles < next_poll_cycle;  // (a reset restarts the counter)
  if (avr->state != cpu_Running || due || at_breakpoint(*g, avr->pc)) {
    if (due) next_poll_cycle = cycle + kPollCycles;
    avr_callback_run_gdb(avr);
  } else {
    avr_callback_run_raw(avr);
  }
}

}  // namespace

GdbStub::GdbStub(avr_t* avr, const std::string& endpoint, bool wait) : avr_(avr) {
  std::string host = "127.0.0.1", port_text = endpoint;
  if (const auto colon = endpoint.rfind(':'); colon != std::string::npos) {
    host = endpoint.substr(0, colon);
    port_text = endpoint.substr(colon + 1);
  }
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 0 || port > 65535) throw ConfigError("--gdb " + endpoint + ": expected PORT or HOST:PORT (port 0..65535)");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) throw ConfigError("--gdb " + endpoint + ": '" + host + "' is not an IPv4 address");

  Fd ours;
  ours.fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  if (ours.fd < 0 || ::setsockopt(ours.fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
      ::bind(ours.fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 || ::listen(ours.fd, 1) != 0) {
    throw ConfigError("--gdb " + endpoint + ": cannot listen there (" + std::strerror(errno) + ")");
  }
  socklen_t length = sizeof address;
  ::getsockname(ours.fd, reinterpret_cast<sockaddr*>(&address), &length);
  address_ = host + ":" + std::to_string(ntohs(address.sin_port));

  // simavr's stub on an ephemeral port of its own choosing (0), then its socket swapped for ours.
  const std::set<int> before = open_descriptors();
  avr_->gdb_port = 0;
  int status = 0;
  const auto sleep = avr_->sleep;  // the runner's: avr_gdb_init's would wait on the wall while the AVR sleeps
  {
    QuietStdout quiet;
    status = avr_gdb_init(avr_);
  }
  avr_->sleep = sleep;
  // Non-zero also makes a crash halt for the debugger (avr_sadly_crashed) instead of ending the run.
  avr_->gdb_port = ntohs(address.sin_port);
  if (status != 0 || avr_->gdb == nullptr) throw ConfigError("--gdb " + endpoint + ": simavr could not start its GDB stub");
  int theirs = -1;
  for (const int fd : open_descriptors()) {
    if (before.count(fd) == 0) {
      int type = 0;
      socklen_t size = sizeof type;
      if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &size) == 0 && type == SOCK_STREAM) theirs = fd;
    }
  }
  if (theirs < 0 || ::dup2(ours.fd, theirs) < 0) {
    avr_deinit_gdb(avr_);
    throw std::runtime_error("--gdb: could not move simavr's GDB stub to " + address_);
  }
  const auto* g = reinterpret_cast<const SimavrGdb*>(avr_->gdb);
  if (g->avr == avr_ && g->listen == theirs && g->s == -1 && g->breakpoints.len == 0 && g->watchpoints.len == 0) {
    avr_->run = run_polling_gdb;
    next_poll_cycle = 0;
  } else {
    std::cerr << "hilbench firmware: --gdb: this simavr's stub is not laid out as 1.6's; keeping its per-instruction polling (slower)\n";
  }
  if (wait) avr_->state = cpu_Stopped;
}

GdbStub::~GdbStub() { avr_deinit_gdb(avr_); }

bool GdbStub::halted() const { return avr_->state == cpu_Stopped; }

void GdbStub::serve(std::uint32_t timeout_us) { avr_gdb_processor(avr_, static_cast<int>(timeout_us)); }

}  // namespace hilbench
