// Timing benchmark of `hilbench serve` (prints numbers; not a test): for the last byte of each reply,
// the time it became readable by the host minus its modelled arrival, and the server's own write time
// minus the model; plus the mean host cycle (command write -> 24th byte read), at 115200 and 250000
// baud, with and without a CPU hog on the other core.
// Usage: bench_timing [CYCLES] [--control-poll] [--dashboard] [--transports]
// --transports: instead, the same host loop at 250000 baud over each transport in one run: the pty,
// raw TCP (--tcp) and RFC 2217 (--rfc2217, DTR raised by hand, Telnet's doubled 0xFF undone), loopback.
// --dashboard: the web dashboard streams state at 100 Hz over a WebSocket to a connected client all
// through each run (the client decodes every frame, as the page does).
// First it measures the floor the OS sets: a bare pty pair, one real-time thread writing one byte at an
// absolute deadline on the master, the same spinning reader on the slave. No emulator can deliver a byte
// to the host sooner or with less jitter than this.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "http/web_client.hpp"
#include "realtime/realtime_thread.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/tcp_client.hpp"
#include "support/temp_dir.hpp"
#include "util/csv_table.hpp"
#include "util/quantiles.hpp"

using namespace hilbench;
using namespace hilbench::test;

namespace {

struct RunResult {
  Quantiles host_late_us, server_late_us, cycle_ms;
  bool realtime = false;
  double stream_hz = 0;  // dashboard frames received per second (--dashboard)
  double frame_cost_us_mean = 0, frame_cost_us_max = 0;  // the server's I/O-thread time per frame
};

// Reads n bytes: sleeps until shortly before the reply can be complete, then spins on a non-blocking
// read, so that the last byte's readable time is measured rather than the host's own wake-up latency
// (a poll() wake-up takes tens of microseconds, more than the 40 µs between bytes at 250000 baud).
// Spinning from the moment of the write would be wrong in another way: the kernel work that moves the
// command from the pty slave to the master is queued on the writer's CPU and would wait for the spinner.
// telnet: the stream doubles 0xFF (RFC 2217); n counts the data bytes.
double read_reply(int fd, std::uint8_t* out, std::size_t n, std::int64_t spin_from_ns, bool telnet = false) {
  sleep_until_ns(spin_from_ns, 0);
  std::size_t got = 0;
  bool half_iac = false;
  std::uint8_t raw[64];
  const std::int64_t give_up = monotonic_ns() + 1'000'000'000;
  while (monotonic_ns() < give_up) {
    const ssize_t r = ::read(fd, raw, std::min(sizeof raw, n - got));
    for (ssize_t i = 0; i < r; ++i) {
      if (telnet && raw[i] == 0xFF && !half_iac) {
        half_iac = true;
        continue;
      }
      half_iac = false;
      out[got++] = raw[i];
    }
    if (got == n) return static_cast<double>(monotonic_ns()) * 1e-9;
  }
  return static_cast<double>(monotonic_ns()) * 1e-9;
}

enum class Transport { pty, tcp, rfc2217 };

const char* transport_name(Transport t) {
  switch (t) {
    case Transport::pty: return "pty";
    case Transport::tcp: return "tcp";
    case Transport::rfc2217: return "rfc2217";
  }
  return "?";
}

// A busy-looping child process (the "CPU hog" load) for as long as it lives.
class CpuHog {
 public:
  explicit CpuHog(bool on) {
    if (!on) return;
    pid_ = fork();
    if (pid_ == 0) {
      volatile unsigned long x = 0;
      while (true) x = x + 1;
    }
  }
  ~CpuHog() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  CpuHog(const CpuHog&) = delete;
  CpuHog& operator=(const CpuHog&) = delete;

 private:
  pid_t pid_ = -1;
};

// One byte per period written on a raw pty master by a real-time thread at an absolute deadline; the
// reader sleeps until 250 µs before it, then spins on the slave. Readable time minus write start.
Quantiles pty_floor(int samples, double period_s, bool hog) {
  const CpuHog busy(hog);
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ::grantpt(master);
  ::unlockpt(master);
  const int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY | O_NONBLOCK);
  termios tio{};
  ::tcgetattr(slave, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(slave, TCSANOW, &tio);
  const std::int64_t period_ns = static_cast<std::int64_t>(period_s * 1e9);
  const std::int64_t first = monotonic_ns() + 50'000'000;
  std::vector<std::int64_t> written(static_cast<std::size_t>(samples), 0);
  std::thread writer([&] {
    (void)make_current_thread_realtime(80);
    for (int i = 0; i < samples; ++i) {
      sleep_until_ns(first + i * period_ns, 60'000);
      written[static_cast<std::size_t>(i)] = monotonic_ns();
      const std::uint8_t byte = static_cast<std::uint8_t>(i);
      if (::write(master, &byte, 1) != 1) break;
    }
  });
  std::vector<double> late_us;
  for (int i = 0; i < samples; ++i) {
    std::uint8_t byte = 0;
    const double t = read_reply(slave, &byte, 1, first + i * period_ns - 250'000);
    late_us.push_back(t * 1e6);
  }
  writer.join();
  for (int i = 0; i < samples; ++i) late_us[static_cast<std::size_t>(i)] -= static_cast<double>(written[static_cast<std::size_t>(i)]) * 1e-3;
  ::close(slave);
  ::close(master);
  return summarize(late_us);
}

RunResult run(long baud, int cycles, double period_s, bool hog, bool control_poll, bool dashboard,
              Transport transport = Transport::pty) {
  TempDir dir;
  const CpuHog busy(hog);
  // On the pty the device follows the speed the host sets; a socket has none, so the device is told.
  std::vector<std::string> args{"--boot-ms", "100", "--record", (dir / "rec.csv").string()};
  if (transport == Transport::pty) args.insert(args.end(), {"--link", (dir / "dev.tty").string(), "--baud", "auto"});
  if (transport == Transport::tcp) args.insert(args.end(), {"--tcp", "127.0.0.1:0", "--baud", std::to_string(baud)});
  if (transport == Transport::rfc2217) args.insert(args.end(), {"--rfc2217", "127.0.0.1:0", "--baud", std::to_string(baud)});
  if (control_poll) args.insert(args.end(), {"--control", "127.0.0.1:0"});
  if (dashboard) args.insert(args.end(), {"--http", "127.0.0.1:0", "--http-rate", "100"});
  ServeProcess server(args);
  // A dashboard page's WebSocket, receiving and decoding the state stream through the whole run.
  std::atomic<bool> watching{dashboard};
  std::atomic<int> frames{0};
  std::atomic<std::int64_t> watch_start{0}, watch_end{0};
  std::thread watcher;
  if (dashboard) {
    watcher = std::thread([&] {
      WebSocketClient ws(http_port(server.ready_line()));
      watch_start = monotonic_ns();
      while (watching) {
        if (ws.next_of("frame", 2.0)) ++frames;
        if (ws.closed()) break;
      }
      watch_end = monotonic_ns();
    });
  }
  // A control client asking for the full state at 100 Hz all through the run (issue: the control channel
  // must not disturb the serial timing).
  std::atomic<bool> polling{control_poll};
  std::atomic<int> polls{0};
  std::thread poller;
  if (control_poll) {
    poller = std::thread([&] {
      ControlClient control(control_port(server.ready_line()));
      std::int64_t next = monotonic_ns();
      while (polling) {
        next += 10'000'000;
        sleep_until_ns(next, 0);
        (void)control.request(R"({"cmd":"state"})");
        ++polls;
      }
    });
  }
  // The host's end: the pty opened like a serial port, or a socket (raw, or Telnet with DTR raised).
  std::optional<SerialHost> serial;
  std::optional<TcpClient> socket;
  int fd = -1;
  const bool telnet = transport == Transport::rfc2217;
  if (transport == Transport::pty) {
    serial.emplace(server.link(), baud);
    open_and_boot(*serial);
    fd = serial->fd();
  } else {
    socket.emplace(port_of(server.link()));
    if (telnet) {
      (void)socket->receive(15);  // the server's option offers
      const std::uint8_t dtr_on[] = {0xFF, 0xFA, 44, 5, 8, 0xFF, 0xF0};
      socket->send(dtr_on);
      (void)socket->receive(7);  // its answer
    }
    std::uint8_t boot[46];
    fd = socket->fd();
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    (void)read_reply(fd, boot, sizeof boot, monotonic_ns(), telnet);  // banner and boot packet
  }
  std::vector<double> host_read_s, cycle_ms;
  std::uint8_t reply[24];
  const float u = 20.0f;
  std::int64_t next = monotonic_ns();
  // The modelled cycle without the loop-poll delay: 28 bytes of wire time plus the firmware's 721.3 µs.
  const std::int64_t expected_cycle_ns = 28 * ((10'000'000'000LL + baud / 2) / baud) + 721'300;
  for (int i = 0; i < cycles; ++i) {
    next += static_cast<std::int64_t>(period_s * 1e9);
    sleep_until_ns(next, 0);
    const std::int64_t t0_ns = monotonic_ns();
    const double t0 = static_cast<double>(t0_ns) * 1e-9;
    if (::write(fd, &u, 4) != 4) break;
    const double t1 = read_reply(fd, reply, 24, t0_ns + expected_cycle_ns - 250'000, telnet);
    host_read_s.push_back(t1);
    cycle_ms.push_back((t1 - t0) * 1e3);
  }
  polling = false;
  if (poller.joinable()) poller.join();
  watching = false;
  if (watcher.joinable()) watcher.join();
  const auto stats = [&] {
    server.stop();
    return server.final_stats();
  }();
  const CsvTable rec = read_csv(dir / "rec.csv");
  const auto boot = rec.numeric_column("boot");
  const auto model = rec.numeric_column("reply_done_model_s");
  const auto wall = rec.numeric_column("reply_done_wall_s");
  std::vector<double> host_late, server_late;
  std::size_t k = 0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (boot[i] != 0) continue;
    if (k < host_read_s.size()) host_late.push_back((host_read_s[k] - model[i]) * 1e6);
    server_late.push_back((wall[i] - model[i]) * 1e6);
    ++k;
  }
  RunResult r;
  r.host_late_us = summarize(host_late);
  r.server_late_us = summarize(server_late);
  r.cycle_ms = summarize(cycle_ms);
  r.realtime = stats.value("realtime_priority", false);
  if (dashboard && stats.contains("dashboard")) {
    r.frame_cost_us_mean = stats["dashboard"].value("frame_cost_us_mean", 0.0);
    r.frame_cost_us_max = stats["dashboard"].value("frame_cost_us_max", 0.0);
  }
  if (dashboard && watch_end > watch_start) r.stream_hz = frames.load() / (static_cast<double>(watch_end - watch_start) * 1e-9);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::max(100, std::atoi(argv[1])) : 3000;
  bool control_poll = false, dashboard = false;
  for (int i = 2; i < argc; ++i) {
    control_poll = control_poll || std::string(argv[i]) == "--control-poll";
    dashboard = dashboard || std::string(argv[i]) == "--dashboard";
  }
  const double period_s = 0.005;
  if (std::find(argv + 1, argv + argc, std::string("--transports")) != argv + argc) {
    std::printf("bench_timing --transports: %d commands per run at a %.0f ms host period, 250000 baud, loopback; last "
                "reply byte, microseconds\n", cycles, period_s * 1e3);
    const Quantiles floor = pty_floor(cycles, period_s, false);
    std::printf("OS floor, bare pty: one byte written -> readable p50/p99/p99.9/max %6.1f %6.1f %7.1f %8.1f\n", floor.p50,
                floor.p99, floor.p999, floor.max);
    std::printf("%-10s %11s | %-32s | %-32s\n", "transport", "cycle mean", "host readable - model p50/p99/p99.9/max",
                "server write - model p50/p99/p99.9/max");
    for (int round = 0; round < 2; ++round) {
      for (const Transport t : {Transport::pty, Transport::tcp, Transport::rfc2217}) {
        const RunResult r = run(250000, cycles, period_s, false, false, false, t);
        std::printf("%-10s %8.3f ms | %6.1f %6.1f %7.1f %8.1f       | %6.1f %6.1f %7.1f %8.1f   %s\n", transport_name(t),
                    r.cycle_ms.mean, r.host_late_us.p50, r.host_late_us.p99, r.host_late_us.p999, r.host_late_us.max,
                    r.server_late_us.p50, r.server_late_us.p99, r.server_late_us.p999, r.server_late_us.max,
                    r.realtime ? "SCHED_FIFO" : "normal priority");
        std::fflush(stdout);
      }
    }
    return 0;
  }
  std::printf("bench_timing: %d commands per run at a %.0f ms host period%s%s; last reply byte, microseconds\n", cycles,
              period_s * 1e3, control_poll ? ", control client polling state at 100 Hz" : "",
              dashboard ? ", dashboard WebSocket streaming at 100 Hz" : "");
  for (const bool hog : {false, true}) {
    const Quantiles floor = pty_floor(cycles, period_s, hog);
    std::printf("OS floor, bare pty, %-8s: one byte written -> readable p50/p99/p99.9/max %6.1f %6.1f %7.1f %8.1f\n",
                hog ? "cpu hog" : "unloaded", floor.p50, floor.p99, floor.p999, floor.max);
    std::fflush(stdout);
  }
  std::printf("%-10s %7s %11s | %-32s | %-32s\n", "load", "baud", "cycle mean", "host readable - model p50/p99/p99.9/max",
              "server write - model p50/p99/p99.9/max");
  for (const bool hog : {false, true}) {
    for (const long baud : {250000L, 115200L}) {
      const RunResult r = run(baud, cycles, period_s, hog, control_poll, dashboard);
      if (dashboard) {
        std::printf("(dashboard stream received at %.1f frames/s; each frame cost the server's I/O thread %.1f us mean, %.1f us max)\n",
                    r.stream_hz, r.frame_cost_us_mean, r.frame_cost_us_max);
      }
      std::printf("%-10s %7ld %8.3f ms | %6.1f %6.1f %7.1f %8.1f       | %6.1f %6.1f %7.1f %8.1f   %s\n", hog ? "cpu hog" : "unloaded",
                  baud, r.cycle_ms.mean, r.host_late_us.p50, r.host_late_us.p99, r.host_late_us.p999, r.host_late_us.max,
                  r.server_late_us.p50, r.server_late_us.p99, r.server_late_us.p999, r.server_late_us.max,
                  r.realtime ? "SCHED_FIFO" : "normal priority");
      std::fflush(stdout);
    }
  }
  std::printf("seed 1.2.1: mean cycle at 115200 measured 3.156 ms on the real device\n");
  return 0;
}
