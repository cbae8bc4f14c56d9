// 50 dashboard pages on one serve process, one of which never reads: its queue stays bounded (frames
// to it are dropped), after DashboardServer::kStalledPageS without taking a frame it is disconnected
// and counted (pages_dropped_stalled), while the 49 others keep streaming and the host on the pty is
// answered throughout. Counts only; the timing under a dashboard is bench_soak's and bench_timing's.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "http/dashboard_server.hpp"
#include "http/web_client.hpp"
#include "reliability/busy_host.hpp"
#include "reliability/process_usage.hpp"
#include "support/control_client.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

// A page that opens the WebSocket and then never reads: a raw socket with a small receive buffer, the
// upgrade written by hand, the 101 answer read, nothing after.
class StalledPage {
 public:
  explicit StalledPage(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int small = 4096;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) throw std::runtime_error("connect");
    const std::string upgrade = "GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                                "Sec-WebSocket-Version: 13\r\n\r\n";
    if (::send(fd_, upgrade.data(), upgrade.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(upgrade.size())) throw std::runtime_error("send");
    std::string answer;
    while (answer.find("\r\n\r\n") == std::string::npos) {
      char c;
      if (::recv(fd_, &c, 1, 0) != 1) throw std::runtime_error("no upgrade answer");
      answer += c;
    }
    if (answer.rfind("HTTP/1.1 101", 0) != 0) throw std::runtime_error("upgrade refused: " + answer);
  }
  ~StalledPage() { ::close(fd_); }
  StalledPage(const StalledPage&) = delete;
  StalledPage& operator=(const StalledPage&) = delete;
  // Reads what the server had queued for it and says whether the connection then ends (the server
  // dropped it), within timeout_s of silence.
  bool drained_to_end(double timeout_s, std::size_t& bytes) {
    char buffer[65536];
    while (true) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) return false;
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) return true;
      bytes += static_cast<std::size_t>(n);
    }
  }

 private:
  int fd_ = -1;
};

// A page that reads every frame, checking that their sequence numbers only increase.
class ReadingPage {
 public:
  explicit ReadingPage(int port) : ws_(port) {
    thread_ = std::thread([this] {
      while (going_ && !ws_.closed()) {
        const auto frame = ws_.next_of("frame", 1.0);
        if (!frame) continue;
        const auto seq = frame->at("seq").get<std::int64_t>();
        if (seq <= last_seq_) ++out_of_order_;
        last_seq_ = seq;
        ++frames_;
      }
      closed_ = ws_.closed();
    });
  }
  ~ReadingPage() { stop(); }
  void stop() {
    going_ = false;
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] int frames() const { return frames_; }
  [[nodiscard]] int out_of_order() const { return out_of_order_; }
  [[nodiscard]] bool closed() const { return closed_; }

 private:
  WebSocketClient ws_;
  std::atomic<bool> going_{true}, closed_{false};
  std::atomic<int> frames_{0}, out_of_order_{0};
  std::atomic<std::int64_t> last_seq_{-1};
  std::thread thread_;
};

TEST(DashboardStall, OnePageOfFiftyNeverReadsItIsDroppedAndCountedTheOthersAndTheDeviceGoOn) {
  TempDir dir;
  ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "50", "--no-realtime", "--http", "127.0.0.1:0", "--http-rate",
                       "50", "--control", "127.0.0.1:0"});
  const int http = http_port(server.ready_line());
  ControlClient control(control_port(server.ready_line()));
  const auto dashboard = [&] { return control.request(R"({"cmd":"state"})").at("counters").at("dashboard"); };
  BusyHost host(server.link());
  std::vector<std::unique_ptr<ReadingPage>> pages;
  for (int i = 0; i < 49; ++i) pages.push_back(std::make_unique<ReadingPage>(http));
  ASSERT_TRUE(eventually([&] { return std::all_of(pages.begin(), pages.end(), [](const auto& p) { return p->frames() > 0; }); }, 60.0))
      << "every page streams";
  const std::int64_t rss_before = process_usage(server.pid()).rss_kb;
  const int host_before = host.commands();

  StalledPage stalled(http);
  std::vector<int> frames_at_stall;
  for (const auto& p : pages) frames_at_stall.push_back(p->frames());
  ASSERT_TRUE(eventually([&] { return dashboard().at("pages_dropped_stalled").get<int>() >= 1; }, 120.0))
      << "the page that never reads is let go";
  const nlohmann::json at_drop = dashboard();
  EXPECT_EQ(at_drop.at("pages_dropped_stalled"), 1) << "only the page that never reads";
  EXPECT_EQ(at_drop.at("pages_connected"), 49);
  // Its frames were dropped meanwhile (a queue of at most 4): at least the 5 s worth it refused.
  EXPECT_GE(at_drop.at("frames_dropped").get<double>(), 50 * DashboardServer::kStalledPageS);
  std::size_t queued_for_it = 0;
  EXPECT_TRUE(stalled.drained_to_end(10.0, queued_for_it)) << "its connection is closed by the server";

  // The others kept streaming, through the stall and after it.
  std::vector<int> frames_at_drop;
  for (std::size_t i = 0; i < pages.size(); ++i) {
    frames_at_drop.push_back(pages[i]->frames());
    EXPECT_GT(frames_at_drop[i], frames_at_stall[i]) << "page " << i << " streamed while the stalled one was held";
  }
  EXPECT_TRUE(eventually(
      [&] {
        for (std::size_t i = 0; i < pages.size(); ++i) {
          if (pages[i]->frames() < frames_at_drop[i] + 10) return false;
        }
        return true;
      },
      60.0))
      << "every page streams on after the drop";
  EXPECT_GT(host.commands(), host_before) << "the host was served meanwhile";
  const std::int64_t rss_after = process_usage(server.pid()).rss_kb;
  for (auto& p : pages) p->stop();
  for (std::size_t i = 0; i < pages.size(); ++i) {
    EXPECT_FALSE(pages[i]->closed()) << "page " << i;
    EXPECT_EQ(pages[i]->out_of_order(), 0) << "page " << i;
  }
  host.stop();
  EXPECT_EQ(host.replies(), host.commands());
  if (kRssTracksHeldMemory) {
    EXPECT_LT(rss_after - rss_before, 16 * 1024) << "kB; the stalled page took " << queued_for_it << " bytes once it read";
  }
  EXPECT_EQ(server.stop(), 0) << server.errors();
  ::testing::Test::RecordProperty("stalled_page_bytes_held", static_cast<int>(queued_for_it));
}

}  // namespace
}  // namespace hilbench::test
