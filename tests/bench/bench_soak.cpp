// bench_soak: one `hilbench serve` under everything at once for MINUTES (default 30), printing one row a
// minute of what the server process holds and how late its replies are; at the end, the targets of
// docs/reliability.md#soak with PASS or MISS. Prints numbers; not a test.
//
// The load, all at the same time, on the real clock:
//   - a host on the pty exchanging at 500 Hz (a command every 2 ms on absolute deadlines, 250000 baud),
//     closing and reopening the port every 30 s (at 15 s, 45 s, ... so that a minute's sample never
//     falls on a reopen);
//   - the web dashboard streaming at 60 Hz to a WebSocket client that decodes every frame;
//   - a control client polling {"cmd":"state"} at 10 Hz;
//   - faults switched through the control channel every 3 s: the next of the list on, 3 s later off.
// Per minute, from /proc/PID of the serve process: VmRSS, open fds, threads; from the control channel:
// packets sent that minute and the last reply byte's lateness (its write minus its modelled instant,
// the release thread's own measurement, restarted each minute with reset_timing) p50/p99/p99.9; the
// host's view (full replies, short ones under the wire faults) and the machine's 1-minute load average.
//
//   build/tests/bench_soak [MINUTES]
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "http/web_client.hpp"
#include "realtime/realtime_thread.hpp"
#include "reliability/process_usage.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr std::int64_t kHostPeriodNs = 2'000'000;        // 500 Hz
constexpr std::int64_t kReopenEveryNs = 30'000'000'000;  // the port closed and opened again
constexpr std::int64_t kReopenOffsetNs = 15'000'000'000;
constexpr std::int64_t kFaultStepNs = 3'000'000'000;     // a fault on, or the one on off
constexpr std::size_t kPacket = 24;

// On for 3 s each, in turn; parameters mild enough that the 500 Hz host keeps exchanging (a 2 ms period
// leaves 160 µs beside the 1.84 ms cycle at 250000 baud). rx_drop and garbage shift the framing until the
// next reopen, as on the device.
const std::vector<nlohmann::json>& fault_cycle() {
  static const std::vector<nlohmann::json> faults = {
      {{"name", "sensor_noise"}, {"sd_deg", 0.5}},   {{"name", "tx_corrupt"}, {"p", 0.001}},
      {{"name", "reply_delay"}, {"spec", "uniform:0:100"}}, {{"name", "sensor_stuck"}},
      {{"name", "rx_corrupt"}, {"p", 0.001}},        {{"name", "loop_jitter"}, {"spec", "uniform:0:40"}},
      {{"name", "sensor_offset"}, {"deg", 5}},       {{"name", "i2c_failure"}},
      {{"name", "tx_drop"}, {"p", 0.001}},           {{"name", "magnet_lost"}},
      {{"name", "thrust_scale"}, {"scale", 0.5}},    {{"name", "i2c_delay"}, {"spec", "fixed:560"}},
      {{"name", "pwm_stuck"}, {"value", 100}},       {{"name", "rx_drop"}, {"p", 0.001}},
      {{"name", "garbage"}, {"bytes", 3}},
  };
  return faults;
}

// What the host saw in one minute.
struct HostMinute {
  std::uint64_t commands = 0, replies = 0, short_replies = 0, reopens = 0;
  std::uint64_t garbled_boots = 0;  // a reopen whose banner or boot packet a wire fault garbled
};

class Host {
 public:
  explicit Host(std::string link) : link_(std::move(link)) {}
  void run(const std::atomic<bool>& going, std::int64_t start_ns) {
    auto port = std::make_unique<SerialHost>(link_, 250000);
    boot(*port);
    std::int64_t next = monotonic_ns();
    std::int64_t next_reopen = start_ns + kReopenOffsetNs;
    float u = 0;
    std::uint8_t buffer[256];
    while (going) {
      if (monotonic_ns() >= next_reopen) {
        port->close();
        port = std::make_unique<SerialHost>(link_, 250000);
        boot(*port);
        next_reopen += kReopenEveryNs;
        next = monotonic_ns();
        std::lock_guard lock(mutex_);
        ++minute_.reopens;
      }
      next += kHostPeriodNs;
      sleep_until_ns(next, 0);
      u = u >= 60.0f ? 20.0f : u + 0.01f;  // a slow ramp: the plant moves, the echoes differ
      std::uint8_t b[4];
      std::memcpy(b, &u, 4);
      if (::write(port->fd(), b, 4) != 4) continue;
      // The reply, until shortly before the next command is due.
      std::size_t got = 0;
      const std::int64_t give_up = next + kHostPeriodNs - 20'000;
      while (got < kPacket) {
        const std::int64_t left_us = (give_up - monotonic_ns()) / 1000;
        if (left_us <= 0) break;
        pollfd p{port->fd(), POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(1, left_us / 1000))) <= 0) continue;
        const ssize_t n = ::read(port->fd(), buffer, sizeof buffer);
        if (n > 0) got += static_cast<std::size_t>(n);
      }
      std::lock_guard lock(mutex_);
      ++minute_.commands;
      ++(got >= kPacket ? minute_.replies : minute_.short_replies);
    }
  }
  // The banner and the boot packet; a wire fault on at that moment may garble them (counted).
  void boot(SerialHost& port) {
    try {
      open_and_boot(port);
    } catch (const std::exception&) {
      std::lock_guard lock(mutex_);
      ++minute_.garbled_boots;
      (void)port.read(4096, 0.05);
    }
  }
  HostMinute take_minute() {
    std::lock_guard lock(mutex_);
    return std::exchange(minute_, {});
  }

 private:
  std::string link_;
  std::mutex mutex_;
  HostMinute minute_;
};

struct Row {
  int minute = 0;
  double load = 0;
  ProcessUsage usage;
  std::uint64_t packets = 0;
  double p50 = 0, p99 = 0, p999 = 0;
  std::uint64_t lateness_count = 0;
  HostMinute host;
  std::uint64_t frames = 0, polls = 0, fault_switches = 0;
};

void print_row(const Row& r) {
  std::printf("%4d %6.2f %8lld %4d %4d %8llu %7.1f %7.1f %7.1f %8llu %6llu %3llu %6llu %5llu %4llu\n", r.minute, r.load,
              static_cast<long long>(r.usage.rss_kb), r.usage.fds, r.usage.threads, static_cast<unsigned long long>(r.packets), r.p50,
              r.p99, r.p999, static_cast<unsigned long long>(r.host.replies), static_cast<unsigned long long>(r.host.short_replies),
              static_cast<unsigned long long>(r.host.reopens), static_cast<unsigned long long>(r.frames),
              static_cast<unsigned long long>(r.polls), static_cast<unsigned long long>(r.fault_switches));
  std::fflush(stdout);
}

const char* verdict(bool met) { return met ? "PASS" : "MISS"; }

int soak(int minutes) {
  TempDir dir;
  ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "100", "--control", "127.0.0.1:0", "--http", "127.0.0.1:0",
                       "--http-rate", "60"});
  const pid_t pid = server.pid();
  const int control = control_port(server.ready_line());
  std::atomic<bool> going{true};
  const std::int64_t start = monotonic_ns();

  Host host(server.link());
  std::thread host_thread([&] { host.run(going, start); });

  std::atomic<std::uint64_t> frames{0};
  std::thread watcher([&] {
    WebSocketClient ws(http_port(server.ready_line()));
    while (going && !ws.closed()) {
      if (ws.next_of("frame", 2.0)) ++frames;
    }
  });

  std::atomic<std::uint64_t> polls{0};
  std::thread poller([&] {
    ControlClient c(control);
    std::int64_t next = monotonic_ns();
    while (going) {
      next += 100'000'000;
      sleep_until_ns(next, 0);
      if (c.request(R"({"cmd":"state"})").value("ok", false)) ++polls;
    }
  });

  std::printf("bench_soak: %d min; serve (pid %d, %s), host 500 Hz on the pty at 250000 baud reopening every 30 s, dashboard 60 Hz "
              "to one WebSocket client, control polled at 10 Hz, a fault switched every 3 s (%zu in turn)\n",
              minutes, static_cast<int>(pid), "real clock", fault_cycle().size());
  std::printf("lateness: last reply byte written minus its modelled instant (the server's release thread), us; load: /proc/loadavg 1 min\n");
  std::printf("%4s %6s %8s %4s %4s %8s %7s %7s %7s %8s %6s %3s %6s %5s %4s\n", "min", "load", "rss_kB", "fds", "thr", "packets", "p50",
              "p99", "p99.9", "replies", "short", "reo", "frames", "polls", "flt");
  ControlClient ctl(control);
  (void)ctl.request(R"({"cmd":"reset_timing"})");
  std::vector<Row> rows;
  std::uint64_t packets_before = 0, frames_before = 0, polls_before = 0, switches = 0;
  std::size_t fault_index = 0;
  std::optional<std::string> fault_on;
  std::int64_t next_fault = start + kFaultStepNs;
  bool realtime = false;
  for (int m = 1; m <= minutes; ++m) {
    const std::int64_t minute_end = start + static_cast<std::int64_t>(m) * 60'000'000'000;
    while (monotonic_ns() < minute_end) {
      sleep_until_ns(std::min(next_fault, minute_end), 0);
      if (monotonic_ns() < next_fault) continue;
      next_fault += kFaultStepNs;
      nlohmann::json request;
      if (fault_on) {
        request = {{"cmd", "clear"}, {"name", *fault_on}};
        fault_on.reset();
      } else {
        request = fault_cycle()[fault_index++ % fault_cycle().size()];
        request["cmd"] = "fault";
        if (request["name"] != "garbage") fault_on = request["name"].get<std::string>();  // garbage is once
      }
      const nlohmann::json reply = ctl.request_json(request);
      if (!reply.value("ok", false)) std::printf("fault switch refused: %s -> %s\n", request.dump().c_str(), reply.dump().c_str());
      ++switches;
    }
    const nlohmann::json state = ctl.request(R"({"cmd":"state"})");
    (void)ctl.request(R"({"cmd":"reset_timing"})");
    const nlohmann::json& counters = state.at("counters");
    Row r;
    r.minute = m;
    r.load = load_average_1min();
    r.usage = process_usage(pid);
    const std::uint64_t packets = counters.at("packets_sent").get<std::uint64_t>();
    r.packets = packets - packets_before;
    packets_before = packets;
    if (counters.contains("last_byte_lateness_us")) {
      const auto& l = counters.at("last_byte_lateness_us");
      r.p50 = l.at("p50").get<double>();
      r.p99 = l.at("p99").get<double>();
      r.p999 = l.at("p999").get<double>();
      r.lateness_count = l.at("count").get<std::uint64_t>();
    }
    realtime = counters.value("realtime_priority", false);
    r.host = host.take_minute();
    r.frames = frames - frames_before;
    frames_before = frames;
    r.polls = polls - polls_before;
    polls_before = polls;
    r.fault_switches = switches;
    switches = 0;
    print_row(r);
    rows.push_back(r);
  }
  going = false;
  host_thread.join();
  poller.join();
  watcher.join();
  server.stop(2);
  const nlohmann::json stopped = server.final_stats();

  // Warm-up: the first two minutes (every fault switched on and off at least once, the port reopened
  // four times, the dashboard's and the control channel's buffers at their working size); the RSS
  // growth is counted from the end of the warm-up.
  const int warmup = minutes >= 3 ? 2 : 0;
  const std::int64_t rss_base = warmup > 0 ? rows[static_cast<std::size_t>(warmup - 1)].usage.rss_kb : rows.front().usage.rss_kb;
  const std::int64_t rss_end = rows.back().usage.rss_kb;
  std::int64_t rss_max_after = rss_base;
  for (std::size_t i = static_cast<std::size_t>(warmup); i < rows.size(); ++i) rss_max_after = std::max(rss_max_after, rows[i].usage.rss_kb);
  const auto [fd_min, fd_max] = std::minmax_element(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.usage.fds < b.usage.fds; });
  const auto [th_min, th_max] =
      std::minmax_element(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.usage.threads < b.usage.threads; });
  const auto worst = std::max_element(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.p99 < b.p99; });
  const double ratio = rows.front().p99 > 0 ? worst->p99 / rows.front().p99 : 0;
  std::printf("server: %s; stopped: packets_sent %llu, tx_refused_by_host %llu, wire_dropped %llu, dashboard frames_dropped %llu\n",
              realtime ? "release thread SCHED_FIFO" : "normal priority (no SCHED_FIFO granted)",
              static_cast<unsigned long long>(stopped.value("packets_sent", 0ULL)),
              static_cast<unsigned long long>(stopped.value("tx_refused_by_host", 0ULL)),
              static_cast<unsigned long long>(stopped.value("wire_dropped", 0ULL)),
              static_cast<unsigned long long>(stopped.contains("dashboard") ? stopped["dashboard"].value("frames_dropped", 0ULL) : 0ULL));
  HostMinute total;
  for (const Row& r : rows) {
    total.commands += r.host.commands;
    total.replies += r.host.replies;
    total.short_replies += r.host.short_replies;
    total.reopens += r.host.reopens;
    total.garbled_boots += r.host.garbled_boots;
  }
  std::printf("host: %llu commands, %llu full replies, %llu short (wire faults, late replies), %llu reopens (%llu boots garbled by a wire fault)\n",
              static_cast<unsigned long long>(total.commands), static_cast<unsigned long long>(total.replies),
              static_cast<unsigned long long>(total.short_replies), static_cast<unsigned long long>(total.reopens),
              static_cast<unsigned long long>(total.garbled_boots));
  std::printf("warm-up: the first %d minute(s); RSS %lld kB at its end, %lld kB at the end, max %lld kB after it\n", warmup,
              static_cast<long long>(rss_base), static_cast<long long>(rss_end), static_cast<long long>(rss_max_after));
  const std::int64_t growth = rss_end - rss_base;
  std::printf("RSS growth after warm-up        %+7lld kB   (target < 1024 kB over 30 min)        %s\n", static_cast<long long>(growth),
              verdict(growth < 1024));
  std::printf("open fds min..max               %4d..%-4d  (target constant)                      %s\n", fd_min->usage.fds, fd_max->usage.fds,
              verdict(fd_min->usage.fds == fd_max->usage.fds));
  std::printf("threads min..max                %4d..%-4d  (target constant)                      %s\n", th_min->usage.threads,
              th_max->usage.threads, verdict(th_min->usage.threads == th_max->usage.threads));
  std::printf("worst minute p99 / first's      %7.2f     (minute %d: %.1f us / %.1f us; target <= 2)  %s\n", ratio, worst->minute, worst->p99,
              rows.front().p99, verdict(ratio <= 2.0));
  return 0;
}

}  // namespace
}  // namespace hilbench::test

int main(int argc, char** argv) {
  const int minutes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
  return hilbench::test::soak(minutes);
}
