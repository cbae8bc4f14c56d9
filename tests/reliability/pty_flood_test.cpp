// A pty host that opens the port, writes 1 MB without reading a byte, and closes. The server takes in
// no more than the modelled wire carries (a 256-byte backlog; the host's writes wait in the pty's buffer,
// as on a real serial port), so nothing it holds grows with what the host wrote; the MCU's 64-byte RX
// buffer overflows and the replies nobody reads are refused, each counted; the next host is served at
// once, bit-exact. The flood runs at 4 Mbaud (--baud auto follows the host) so that the megabyte takes
// 2.6 s of wire instead of the 42 s it takes at the device's 250000.
#include <gtest/gtest.h>

#include <cstring>

#include "reliability/busy_host.hpp"
#include "reliability/process_usage.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

// 100 commands, each answered with its own bits echoed.
int exchanges_echoed(SerialHost& host, float from) {
  int echoed = 0;
  for (int i = 0; i < 100; ++i) {
    const float u = from + 0.25f * static_cast<float>(i);
    host.write(float_bytes(u));
    const auto reply = host.read(24);
    if (reply.size() == 24 && AeroPacket::decode(reply).control == u) ++echoed;
  }
  return echoed;
}

TEST(PtyFlood, AHostWritesAMegabyteWithoutReadingAndClosesNothingGrowsTheNextHostIsServed) {
  TempDir dir;
  ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "50", "--no-realtime", "--baud", "auto", "--control", "127.0.0.1:0"});
  ControlClient control(control_port(server.ready_line()));
  {
    SerialHost warm(server.link(), 250000);
    open_and_boot(warm);
    ASSERT_EQ(exchanges_echoed(warm, 20.0f), 100);
  }
  const ProcessUsage before = process_usage(server.pid());

  constexpr std::size_t kFlood = 1024 * 1024;
  {
    SerialHost flood(server.link(), 4'000'000);
    // Commands of 30 % thrust, back to back: valid bytes, far more of them than the device can take.
    std::vector<std::uint8_t> bytes;
    bytes.reserve(kFlood);
    while (bytes.size() < kFlood) {
      const auto b = float_bytes(30.0f);
      bytes.insert(bytes.end(), b.begin(), b.end());
    }
    flood.write(bytes);  // returns once the pty has taken the last byte
    flood.close();
  }
  const ProcessUsage flooded = process_usage(server.pid());
  // The next host opens once the server has seen the flood's close: what the device sent and the flood
  // never read is dropped then (a host opening within that moment could still read it: inotify reports
  // a close a little after it happens; docs/reliability.md).
  ASSERT_TRUE(eventually([&] { return !control.request(R"({"cmd":"state"})").at("host_connected").get<bool>(); }, 30.0));

  // The next host is a pyserial-like one: its open drops what the port received before it. The server
  // empties the slave's queue when a host leaves and again when one arrives, but the kernel can hand the
  // line discipline bytes written before the close after both, and a host that reads at once gets them
  // (1 run in 3 of the sanitizer pass did; docs/reliability.md).
  SerialHost next(server.link(), 250000);
  next.discard_input();
  open_and_boot(next);
  EXPECT_EQ(exchanges_echoed(next, 40.0f), 100) << "the next host is served bit-exact";
  EXPECT_TRUE(next.read(1, 0.2).empty()) << "and gets nothing of the flood's";
  const ProcessUsage after = process_usage(server.pid());
  EXPECT_EQ(after.fds, before.fds);
  EXPECT_EQ(after.threads, before.threads);
  if (kRssTracksHeldMemory) {
    EXPECT_LT(flooded.rss_kb - before.rss_kb, 2048) << "kB taken for a 1 MB flood";
  }
  if (kRssTracksHeldMemory) {
    EXPECT_LT(after.rss_kb - before.rss_kb, 2048) << "kB";
  }
  next.close();

  ASSERT_EQ(server.stop(), 0) << server.errors();
  const nlohmann::json stats = server.final_stats();
  EXPECT_GT(stats.at("host_held_back").get<int>(), 0) << "the flood was held back at the wire";
  EXPECT_GT(stats.at("rx_dropped_overflow").get<std::size_t>(), kFlood / 2) << "the 64-byte RX buffer overflowed, as on the device";
  EXPECT_GT(stats.at("tx_refused_by_host").get<std::size_t>(), 0u) << "the replies nobody read";
  EXPECT_LE(stats.at("rx_bytes").get<std::size_t>(), kFlood + 4 * 200) << "nothing read twice";
}

}  // namespace
}  // namespace hilbench::test
