// The control channel under a crowd: 100 clients at once, 1000 requests each, one of them sending only
// garbage, while a host exchanges on the pty; and a client that sends and never reads. Every valid
// request is answered, every bad line is one error reply and one count, the device keeps serving, and
// what a client makes the server hold is bounded. Counts only: how the timing fares under this load is
// bench_soak's (docs/reliability.md).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>

#include <atomic>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "reliability/busy_host.hpp"
#include "reliability/process_usage.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/tcp_client.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr int kClients = 100;
constexpr int kRequests = 1000;

// Reads reply lines from a raw socket until `expected` have come or the peer goes quiet for timeout_s;
// counts those with "ok": false.
struct LineCount {
  int lines = 0, errors = 0, unparsable = 0;
};
LineCount read_replies(int fd, int expected, double timeout_s) {
  LineCount c;
  std::string pending;
  char buffer[8192];
  while (c.lines < expected) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) break;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    pending.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos; pending.erase(0, nl + 1)) {
      ++c.lines;
      try {
        if (!nlohmann::json::parse(pending.substr(0, nl)).value("ok", true)) ++c.errors;
      } catch (const nlohmann::json::exception&) {
        ++c.unparsable;
      }
    }
  }
  return c;
}

// Random bytes (seeded), no newline inside, `lines` lines of 1..200 bytes each, then one line over the
// channel's 64 KiB limit.
std::string garbage_lines(int lines, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> length(1, 200), byte(0, 255);
  std::string out;
  for (int i = 0; i < lines; ++i) {
    for (int k = length(rng); k > 0; --k) {
      char c = static_cast<char>(byte(rng));
      if (c == '\n') c = '\x01';
      out += c;
    }
    out += '\n';
  }
  out += std::string(70 * 1024, '{') + "\n";
  return out;
}

TEST(ControlFlood, HundredClientsThousandRequestsEachOneSendingGarbageAllAnsweredDeviceServing) {
  TempDir dir;
  ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "50", "--no-realtime", "--control", "127.0.0.1:0"});
  const int port = control_port(server.ready_line());
  BusyHost host(server.link());
  constexpr int kGarbageLines = 1000;
  std::atomic<int> answered{0}, refused{0}, failed_clients{0};
  LineCount garbage_replies;
  std::atomic<int> host_commands_during{-1};
  {
    std::vector<std::thread> clients;
    const int host_before = host.commands();
    for (int c = 0; c < kClients; ++c) {
      clients.emplace_back([&, c] {
        if (c == 0) {
          // The garbage client: writes everything without waiting, reads the replies on the side.
          TcpClient raw(port);
          if (!raw.connected()) {
            ++failed_clients;
            return;
          }
          std::thread reader([&] { garbage_replies = read_replies(raw.fd(), kGarbageLines + 1, 20.0); });
          raw.send(garbage_lines(kGarbageLines, 18));
          reader.join();
          return;
        }
        try {
          ControlClient client(port);
          for (int i = 0; i < kRequests; ++i) {
            // Mostly a knob turn (cheap), now and then the whole state (the heaviest reply).
            const std::string request = i % 100 == 99 ? R"({"cmd":"state"})" : R"({"cmd":"set","pot":)" + std::to_string((c + i) % 101) + "}";
            (client.request(request).value("ok", false) ? answered : refused)++;
          }
        } catch (const std::exception&) {
          ++failed_clients;
        }
      });
    }
    for (auto& t : clients) t.join();
    host_commands_during = host.commands() - host_before;
  }
  host.stop();
  EXPECT_EQ(failed_clients, 0);
  EXPECT_EQ(answered, (kClients - 1) * kRequests) << "every valid request answered ok";
  EXPECT_EQ(refused, 0);
  EXPECT_EQ(garbage_replies.lines, kGarbageLines + 1) << "one reply per garbage line and one for the overlong line";
  EXPECT_EQ(garbage_replies.errors, kGarbageLines + 1);
  EXPECT_EQ(garbage_replies.unparsable, 0) << "every error reply is valid JSON, whatever bytes it quotes";
  // The device kept serving through it: the host's commands were each answered, bit-exact, during the flood.
  EXPECT_GT(host_commands_during, 0);
  EXPECT_EQ(host.replies(), host.commands());
  ASSERT_EQ(server.stop(), 0) << server.errors();
  const nlohmann::json stats = server.final_stats();
  EXPECT_EQ(stats.at("control_errors"), kGarbageLines + 1) << "the garbage is counted, line by line";
  EXPECT_EQ(stats.at("control_requests").get<int>(), (kClients - 1) * kRequests + kGarbageLines);
  EXPECT_EQ(stats.at("commands"), host.commands());
  ::testing::Test::RecordProperty("last_byte_lateness_us", stats.value("last_byte_lateness_us", nlohmann::json()).dump());
}

// A client that pipelines requests and never reads its replies: the server stops reading from it once
// its replies queue up past ControlServer::kMaxQueuedReplyBytes (TCP then holds the client back), so
// what it makes the server hold is bounded, while the other clients and the host are served.
TEST(ControlFlood, AClientThatNeverReadsIsHeldBackNotBuffered) {
  TempDir dir;
  ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "50", "--no-realtime", "--control", "127.0.0.1:0"});
  const int port = control_port(server.ready_line());
  BusyHost host(server.link());
  ControlClient other(port);
  const auto requests_seen = [&] { return other.request(R"({"cmd":"state"})").at("counters").at("control_requests").get<std::int64_t>(); };
  (void)requests_seen();  // the server's buffers at their working size
  const std::int64_t rss_before = process_usage(server.pid()).rss_kb;
  const std::int64_t requests_before = requests_seen();

  TcpClient greedy(port);
  ASSERT_TRUE(greedy.connected());
  ::fcntl(greedy.fd(), F_SETFL, ::fcntl(greedy.fd(), F_GETFL) | O_NONBLOCK);
  // Each line asks for the whole state (some 5 kB of reply for 16 bytes of request): 256 kB of them, or
  // fewer if the socket takes no more for a second. Without a bound the server would read them all and
  // keep some 80 MB of replies for a client that never reads them.
  const std::string line = "{\"cmd\":\"state\"}\n";
  std::string chunk;
  for (int i = 0; i < 64; ++i) chunk += line;
  std::size_t sent = 0;
  while (sent < 256 * 1024) {
    const ssize_t n = ::send(greedy.fd(), chunk.data(), chunk.size(), MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    pollfd p{greedy.fd(), POLLOUT, 0};
    if (::poll(&p, 1, 1000) == 0) break;  // held back
  }
  const std::int64_t sent_requests = static_cast<std::int64_t>(sent / line.size());
  // Once the server has stopped taking the greedy client's requests, only this client's own look moves
  // the count.
  std::int64_t answered = 0;
  EXPECT_TRUE(eventually(
      [&] {
        const std::int64_t a = requests_seen();
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        const std::int64_t b = requests_seen();
        answered = b - requests_before - 1;
        return b - a == 1;
      },
      60.0));
  const std::int64_t greedy_answered = answered - 1;  // less the first look
  EXPECT_LT(greedy_answered, sent_requests) << "the server stopped reading the client that reads nothing";
  // Served meanwhile: another client and the host.
  EXPECT_TRUE(other.request(R"({"cmd":"set","pot":40})").value("ok", false));
  const int commands = host.commands();
  EXPECT_TRUE(eventually([&] { return host.commands() >= commands + 20; }, 30.0)) << "the host is served";
  const std::int64_t rss_after = process_usage(server.pid()).rss_kb;
  if (kRssTracksHeldMemory) {
    EXPECT_LT(rss_after - rss_before, 16 * 1024) << "kB held for " << greedy_answered << " unread replies";
  }
  ::testing::Test::RecordProperty("greedy_requests_sent", static_cast<int>(sent_requests));
  ::testing::Test::RecordProperty("greedy_requests_answered", static_cast<int>(greedy_answered));
  greedy.close();
  host.stop();
  EXPECT_EQ(host.replies(), host.commands());
  EXPECT_EQ(server.stop(), 0) << server.errors();
}

}  // namespace
}  // namespace hilbench::test
