// bench_density: how many students one lab machine serves. One load generator (this process, one
// thread, epoll) opens every seat's pty and closes a PID loop at 50 Hz on each, as the C++ example host
// does (control_math's AeroShield PID, 30 deg), the seats' sample instants spread over the period as
// independent students' are. Against `hilbench lab --seats N` (batched pacing: one release thread) for
// N in the list, and, up to --separate-max, N separate `hilbench serve` processes (precise pacing, a
// release thread each: today's way). Per run: server CPU (% of one core, from /proc: utime + stime of
// every server process over the measured window), CPU per seat-cycle, the server's last-byte lateness
// against the model (its own measurement, per seat, aggregated), replies later than the next sample
// (missed), echo mismatches.
//
//   build/tests/bench_density [--seats 1,50,100,200,400] [--seconds 10] [--separate 1,48] [--pacing batched] [--realtime]
#include <fcntl.h>
#include <signal.h>
#include <sys/epoll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "control_math/aeroshield_pid_tuning.hpp"
#include "control_math/pid.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr double kPeriodS = 0.02;
constexpr std::size_t kPacket = 24;
constexpr std::size_t kBanner = 22;  // "--- MCU starting ---\r\n"

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// utime + stime of a process, seconds.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(field);
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Seat {
  int fd = -1;
  controllers::Pid pid{controllers::aeroshield_pid_config()};
  std::int64_t next_send = 0;
  std::int64_t sent_at = 0;
  float sent = 0;
  bool waiting = false;
  std::vector<std::uint8_t> rx;
  double angle = 0;
  std::uint64_t replies = 0, missed = 0, mismatches = 0;
};

struct LoadResult {
  std::uint64_t cycles = 0, missed = 0, mismatches = 0, boot_failures = 0;
  double window_s = 0;
};

// Opens every link, waits for each banner and boot packet, then runs the loops for `seconds`;
// `on_window` is called at the start and the end of the measured window (CPU readings).
LoadResult run_load(const std::vector<std::string>& links, double seconds, const std::function<void(bool start)>& on_window) {
  std::vector<Seat> seats(links.size());
  // Opened raw at the device's 250000 baud (termios2): a host at another speed would read garbage, as
  // from the real board.
  std::vector<std::unique_ptr<SerialHost>> ports;
  const int ep = epoll_create1(EPOLL_CLOEXEC);
  for (std::size_t i = 0; i < links.size(); ++i) {
    ports.push_back(std::make_unique<SerialHost>(links[i], 250000));
    seats[i].fd = ports.back()->fd();
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u64 = i;
    epoll_ctl(ep, EPOLL_CTL_ADD, seats[i].fd, &ev);
  }
  LoadResult result;
  // Boot: every seat's banner and boot packet (the open reset each MCU).
  std::vector<epoll_event> events(256);
  std::uint8_t buffer[4096];
  std::size_t booted = 0;
  const std::int64_t boot_deadline = now_ns() + 30'000'000'000;
  while (booted < seats.size() && now_ns() < boot_deadline) {
    const int n = epoll_wait(ep, events.data(), static_cast<int>(events.size()), 100);
    for (int e = 0; e < n; ++e) {
      Seat& s = seats[events[e].data.u64];
      const ssize_t got = ::read(s.fd, buffer, sizeof buffer);
      if (got <= 0) continue;
      const bool was = s.rx.size() >= kBanner + kPacket;
      s.rx.insert(s.rx.end(), buffer, buffer + got);
      if (!was && s.rx.size() >= kBanner + kPacket) ++booted;
    }
  }
  result.boot_failures = seats.size() - booted;
  const std::int64_t period = static_cast<std::int64_t>(kPeriodS * 1e9);
  const std::int64_t start = now_ns() + 50'000'000;
  for (std::size_t i = 0; i < seats.size(); ++i) {
    seats[i].rx.clear();
    // Independent students: sample instants spread over the period.
    seats[i].next_send = start + static_cast<std::int64_t>(i) * period / static_cast<std::int64_t>(seats.size());
  }
  const std::int64_t warmup_end = start + 1'000'000'000;
  const std::int64_t end = warmup_end + static_cast<std::int64_t>(seconds * 1e9);
  bool measuring = false;
  while (true) {
    const std::int64_t now = now_ns();
    if (!measuring && now >= warmup_end) {
      measuring = true;
      on_window(true);
      for (Seat& s : seats) s.replies = s.missed = s.mismatches = 0;
    }
    if (now >= end) break;
    std::int64_t next = end;
    for (Seat& s : seats) {
      if (s.next_send <= now) {
        if (s.waiting) ++s.missed;  // no whole reply before the next sample instant
        const double u = s.pid.update(30.0, s.angle, kPeriodS);
        s.sent = static_cast<float>(u);
        std::uint8_t b[4];
        std::memcpy(b, &s.sent, 4);
        s.rx.clear();
        if (::write(s.fd, b, 4) == 4) {
          s.waiting = true;
          s.sent_at = now;
        }
        s.next_send += period;
      }
      next = std::min(next, s.next_send);
    }
    const int timeout_ms = static_cast<int>(std::max<std::int64_t>(0, (next - now_ns()) / 1'000'000));
    const int n = epoll_wait(ep, events.data(), static_cast<int>(events.size()), timeout_ms);
    for (int e = 0; e < n; ++e) {
      Seat& s = seats[events[e].data.u64];
      const ssize_t got = ::read(s.fd, buffer, sizeof buffer);
      if (got <= 0) continue;
      s.rx.insert(s.rx.end(), buffer, buffer + got);
      if (s.waiting && s.rx.size() >= kPacket) {
        float output = 0, control = 0;
        std::memcpy(&output, s.rx.data() + 4, 4);
        std::memcpy(&control, s.rx.data() + 8, 4);
        if (std::memcmp(&control, &s.sent, 4) != 0 || s.rx.size() != kPacket) ++s.mismatches;
        s.angle = output;
        s.waiting = false;
        ++s.replies;
      }
    }
  }
  on_window(false);
  result.window_s = seconds;
  for (Seat& s : seats) {
    result.cycles += s.replies;
    result.missed += s.missed;
    result.mismatches += s.mismatches;
  }
  ::close(ep);
  return result;
}

struct Lateness {
  double p50 = 0, p99 = 0, max = 0;
};
// Per-seat quantiles from the servers' stopped counters: median of the seats' p50, worst p99, worst max.
Lateness aggregate(const std::vector<nlohmann::json>& seat_stats) {
  std::vector<double> p50;
  Lateness l;
  for (const auto& s : seat_stats) {
    if (!s.contains("last_byte_lateness_us")) continue;
    const auto& q = s.at("last_byte_lateness_us");
    p50.push_back(q.at("p50").get<double>());
    l.p99 = std::max(l.p99, q.at("p99").get<double>());
    l.max = std::max(l.max, q.at("max").get<double>());
  }
  if (!p50.empty()) {
    std::nth_element(p50.begin(), p50.begin() + static_cast<long>(p50.size() / 2), p50.end());
    l.p50 = p50[p50.size() / 2];
  }
  return l;
}

void print_row(const char* how, std::size_t n, double cpu_s, const LoadResult& r, const Lateness& l) {
  const double cpu_pct = 100.0 * cpu_s / r.window_s;
  const double per_cycle_us = r.cycles > 0 ? cpu_s * 1e6 / static_cast<double>(r.cycles) : 0;
  std::printf("%-22s %5zu %9.1f %12.1f %9.0f %9.0f %9.0f %8llu %8llu %6llu %8llu\n", how, n, cpu_pct, per_cycle_us, l.p50, l.p99, l.max,
              static_cast<unsigned long long>(r.cycles), static_cast<unsigned long long>(r.missed),
              static_cast<unsigned long long>(r.mismatches), static_cast<unsigned long long>(r.boot_failures));
  std::fflush(stdout);
}

bool g_realtime = false;  // --realtime: the servers may ask for SCHED_FIFO (the lab's and serve's default)

void bench_lab(std::size_t n, double seconds, const std::string& pacing) {
  TempDir dir;
  std::vector<std::string> args{"--seats", std::to_string(n), "--boot-ms", "200", "--link-dir", (dir / "lab").string(), "--pacing", pacing,
                                "--control", "127.0.0.1:0"};
  if (!g_realtime) args.emplace_back("--no-realtime");
  ServeProcess lab = ServeProcess::lab(args, "s01", 60.0);
  ControlClient control(control_port(lab.lab_ready_line()));
  std::vector<std::string> links;
  for (const std::string& line : lab.seat_lines()) links.push_back(line.substr(line.find(' ', 5) + 1, line.find(" -> ") - line.find(' ', 5) - 1));
  double cpu0 = 0, cpu = 0;
  const pid_t pid = lab.pid();
  const LoadResult r = run_load(links, seconds, [&](bool start) {
    // The lateness of the measured window only (not the class's simultaneous boot).
    if (start) (void)control.request_json({{"cmd", "reset_timing"}});
    (start ? cpu0 : cpu) = cpu_seconds(pid);
  });
  lab.stop(2, 60.0);
  const std::string out = lab.output();
  const nlohmann::json stopped = nlohmann::json::parse(out.substr(out.rfind("stopped ") + 8));
  std::vector<nlohmann::json> seats;
  for (const auto& [name, s] : stopped.at("seats").items()) seats.push_back(s);
  print_row(("lab, " + pacing).c_str(), n, cpu - cpu0, r, aggregate(seats));
}

void bench_separate(std::size_t n, double seconds) {
  TempDir dir;
  std::vector<std::unique_ptr<ServeProcess>> servers;
  std::vector<std::string> links;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string link = (dir / ("s" + std::to_string(i) + ".tty")).string();
    servers.push_back(std::make_unique<ServeProcess>(
        g_realtime ? std::vector<std::string>{"--link", link, "--boot-ms", "200", "--seed", std::to_string(i + 1), "--control", "127.0.0.1:0"}
                   : std::vector<std::string>{"--link", link, "--boot-ms", "200", "--seed", std::to_string(i + 1), "--control", "127.0.0.1:0",
                                              "--no-realtime"},
        60.0));
    links.push_back(link);
  }
  std::vector<double> cpu0(n), cpu1(n);
  const LoadResult r = run_load(links, seconds, [&](bool start) {
    for (std::size_t i = 0; i < n; ++i) {
      if (start) (void)ControlClient(control_port(servers[i]->ready_line())).request_json({{"cmd", "reset_timing"}});
      (start ? cpu0 : cpu1)[i] = cpu_seconds(servers[i]->pid());
    }
  });
  double cpu = 0;
  for (std::size_t i = 0; i < n; ++i) cpu += cpu1[i] - cpu0[i];
  std::vector<nlohmann::json> seats;
  for (auto& s : servers) {
    s->stop(2, 60.0);
    seats.push_back(s->final_stats());
  }
  print_row("separate serve, precise", n, cpu, r, aggregate(seats));
}

std::vector<std::size_t> list(const std::string& text) {
  std::vector<std::size_t> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    if (!item.empty()) out.push_back(std::stoul(item));
  }
  return out;
}

}  // namespace
}  // namespace hilbench::test

int main(int argc, char** argv) {
  using namespace hilbench::test;
  std::string seats = "1,50,100,200,400", separate = "1,48", pacing = "batched";
  double seconds = 10;
  for (int i = 1; i < argc; i += 2) {
    std::string a = argv[i];
    if (a == "--realtime") {
      g_realtime = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) a.clear();
    if (a == "--seats") seats = argv[i + 1];
    else if (a == "--separate") separate = argv[i + 1];
    else if (a == "--seconds") seconds = std::stod(argv[i + 1]);
    else if (a == "--pacing") pacing = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: bench_density [--seats 1,50,100,200,400] [--separate 1,48] [--seconds 10] [--pacing batched|precise] [--realtime]\n");
      return 2;
    }
  }
  signal(SIGPIPE, SIG_IGN);
  std::printf("# 50 Hz PID on every seat, %g s measured after 1 s of warm-up; lateness: the servers' last byte vs the model, us\n", seconds);
  std::printf("%-22s %5s %9s %12s %9s %9s %9s %8s %8s %6s %8s\n", "server", "seats", "cpu_%", "us/seat-cyc", "late_p50", "late_p99",
              "late_max", "replies", "missed", "echo!", "no_boot");
  for (const std::size_t n : list(seats)) bench_lab(n, seconds, pacing);
  for (const std::size_t n : list(separate)) bench_separate(n, seconds);
  return 0;
}
