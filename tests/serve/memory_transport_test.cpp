// The device served to an in-process host (what scenarios use): the same session, lockstep, no pty.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <cstring>
#include <string>

#include "serve/serve_session.hpp"
#include "support/serial_host.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::test {
namespace {

struct InProcessDevice {
  explicit InProcessDevice(std::uint64_t seed = 1) {
    ServeOptions options;
    options.clock = ClockMode::lockstep;
    options.ts_s = 0.01;
    options.device.seed = seed;
    options.realtime = false;
    options.device.loop_jitter = "uniform:0:8";
    auto transport = std::make_unique<MemoryTransport>();
    line = transport.get();
    session = std::make_unique<ServeSession>(io, options, std::move(transport));
    (void)session->start();
  }
  std::vector<std::uint8_t> command(float u) {
    std::uint8_t b[4];
    std::memcpy(b, &u, 4);
    line->host_write(b, 0);
    return line->host_take();
  }
  boost::asio::io_context io;
  MemoryTransport* line = nullptr;
  std::unique_ptr<ServeSession> session;
};

TEST(MemoryTransport, OpenBootsAndEachCommandIsAnsweredAtOnceInLockstep) {
  InProcessDevice device;
  device.line->host_open(0);
  const std::vector<std::uint8_t> boot = device.line->host_take();
  const std::string banner = "--- MCU starting ---\r\n";
  ASSERT_EQ(boot.size(), banner.size() + 24);
  EXPECT_EQ(std::string(boot.begin(), boot.begin() + static_cast<long>(banner.size())), banner);
  std::uint32_t previous = AeroPacket::decode({boot.end() - 24, boot.end()}).time;
  for (int i = 0; i < 200; ++i) {
    const auto reply = device.command(40.0f);
    ASSERT_EQ(reply.size(), 24u) << "command " << i;
    const AeroPacket p = AeroPacket::decode(reply);
    EXPECT_EQ(p.control, 40.0f);
    if (i > 0) {
      // One host period of simulated time, give or take the loop-poll jitter (0..8 µs, 4 µs micros).
      EXPECT_NEAR(static_cast<double>(p.dt), 10000.0, 8.0);
    }
    EXPECT_EQ(p.time - previous, p.dt);
    previous = p.time;
  }
  EXPECT_EQ(device.session->packets_sent(), 201u);
}

TEST(MemoryTransport, SameSeedSameBytes) {
  const auto run = [](std::uint64_t seed) {
    InProcessDevice device(seed);
    device.line->host_open(0);
    std::vector<std::uint8_t> all = device.line->host_take();
    for (int i = 0; i < 300; ++i) {
      const auto reply = device.command(static_cast<float>(i % 100));
      all.insert(all.end(), reply.begin(), reply.end());
    }
    return all;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8)) << "the loop jitter is drawn from the seed";
}

TEST(MemoryTransport, AHostThatNeverReadsIsRefusedNotBuffered) {
  InProcessDevice device;
  device.line->host_open(0);
  std::uint8_t b[4] = {0, 0, 0x20, 0x42};
  for (int i = 0; i < 1000; ++i) device.line->host_write(b, 0);
  EXPECT_LE(device.line->host_available(), 4096u);
  EXPECT_GT(device.session->stats_json()["tx_refused_by_host"].get<int>(), 0);
}

}  // namespace
}  // namespace hilbench::test
