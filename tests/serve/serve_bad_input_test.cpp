// Bad input on the serial line: each case has a documented behaviour and a counter, and the server
// keeps serving the next host.
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#include "serve_fixture.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

// The record's column for command packets only (whether the power-on boot packet was sent before the
// host's open reset the MCU depends on timing).
std::vector<double> command_rows(const CsvTable& rec, const std::string& column) {
  const auto boot = rec.numeric_column("boot");
  const auto values = rec.numeric_column(column);
  std::vector<double> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (boot[i] == 0) out.push_back(values[i]);
  }
  return out;
}

TEST_F(ServeTest, NonFiniteNegativeAndHugeCommandsAreSafeAndEchoed) {
  start({"--record", (dir_ / "rec.csv").string()});
  auto host = open_host();
  open_and_boot(*host);
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values{std::nanf(""), inf, -inf, -5.0f, -1e30f, 1e30f, 101.0f, 100.0f, 0.5f};
  for (const float u : values) {
    const AeroPacket p = exchange(*host, u);
    std::uint32_t sent = 0;
    std::memcpy(&sent, &u, 4);
    EXPECT_EQ(p.control_bits, sent);
  }
  server_->stop();
  EXPECT_EQ(server_->final_stats()["nonfinite_commands"], 3);
  // Default (seed text): saturate to [0, 100] %, NaN/Inf -> 0.
  const auto pwm = command_rows(read_csv(dir_ / "rec.csv"), "pwm");
  const std::vector<double> expected{0, 0, 0, 0, 0, 255, 255, 255, 1};
  ASSERT_EQ(pwm.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(pwm[i], expected[i]) << values[i];
}

TEST_F(ServeTest, AvrPwmModeReproducesThePublishedSketchWrapAround) {
  start({"--record", (dir_ / "rec.csv").string(), "--pwm", "avr"});
  auto host = open_host();
  open_and_boot(*host);
  // docs/reference/aeroshield-mcu.md section 3, measured on an ATmega328P in simavr.
  const std::vector<std::pair<float, int>> table{{0, 0},     {1, 2},     {50, 127},  {99.9f, 254}, {100, 255}, {100.5f, 0},
                                                 {101, 1},   {120, 50},  {150, 126}, {200, 254},   {1000, 246}, {-0.1f, 0},
                                                 {-1, 254},  {-10, 231}, {-50, 129}, {1e10f, 0},   {std::nanf(""), 0}};
  for (const auto& [u, pwm] : table) exchange(*host, u);
  server_->stop();
  const auto pwm = command_rows(read_csv(dir_ / "rec.csv"), "pwm");
  ASSERT_EQ(pwm.size(), table.size());
  for (std::size_t i = 0; i < table.size(); ++i) EXPECT_EQ(pwm[i], table[i].second) << table[i].first;
}

TEST_F(ServeTest, StrayByteShiftsFramingUntilTheNextReset) {
  start();
  {
    auto host = open_host();
    open_and_boot(*host);
    EXPECT_EQ(exchange(*host, 10.0f).control, 10.0f);
    host->write({0xAA});  // one stray byte: every later command is decoded one byte off
    const auto ten = float_bytes(10.0f);
    for (int i = 0; i < 5; ++i) {
      host->write(ten);
      const AeroPacket p = AeroPacket::decode(host->read(24));
      // The MCU sees [previous tail..., new head...]: the echo shows the shift.
      std::vector<std::uint8_t> expected = i == 0 ? std::vector<std::uint8_t>{0xAA, ten[0], ten[1], ten[2]}
                                                  : std::vector<std::uint8_t>{ten[3], ten[0], ten[1], ten[2]};
      std::uint32_t bits = 0;
      std::memcpy(&bits, expected.data(), 4);
      EXPECT_EQ(p.control_bits, bits) << i;
    }
  }
  // Reopening resets the MCU (DTR): the buffered tail byte is discarded and framing is right again.
  auto host = open_host();
  open_and_boot(*host);
  EXPECT_EQ(exchange(*host, 10.0f).control, 10.0f);
  server_->stop();
  const auto stats = server_->final_stats();
  EXPECT_GE(stats["framing_suspect"].get<int>(), 4);  // the stray byte may share a read with the next command
  EXPECT_EQ(stats["rx_discarded_reset"], 1) << "the tail of the last shifted command";
}

TEST_F(ServeTest, BurstBeyondTheRxBufferDropsBytes) {
  start();
  auto host = open_host();
  open_and_boot(*host);
  // 400 bytes at once: they land at the wire rate (40 µs each) while the MCU takes ~1.8 ms per
  // command, so the 64-byte ring buffer (63 usable) overflows and later bytes are lost.
  std::vector<std::uint8_t> burst;
  for (int i = 0; i < 100; ++i) {
    const auto b = float_bytes(static_cast<float>(i));
    burst.insert(burst.end(), b.begin(), b.end());
  }
  host->write(burst);
  std::vector<std::uint8_t> replies = host->read(24 * 100, 3.0);
  ASSERT_EQ(replies.size() % 24, 0u);
  const std::size_t packets = replies.size() / 24;
  EXPECT_LT(packets, 100u);
  server_->stop();
  const auto stats = server_->final_stats();
  const auto dropped = stats["rx_dropped_overflow"].get<std::size_t>();
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(packets, (400 - dropped) / 4) << "every byte not dropped was answered in 4-byte commands";
  EXPECT_EQ(stats["rx_buffered"].get<std::size_t>(), (400 - dropped) % 4);
}

TEST_F(ServeTest, HostClosingMidCommandDoesNotStopTheServer) {
  start();
  {
    auto host = open_host();
    open_and_boot(*host);
    host->write({0x00, 0x00});  // half a command, then gone
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  auto host = open_host();
  open_and_boot(*host);
  EXPECT_EQ(exchange(*host, 42.0f).control, 42.0f);
  server_->stop();
  EXPECT_EQ(server_->final_stats()["rx_discarded_reset"], 2);
}

TEST_F(ServeTest, HostThatNeverReadsNeitherBlocksNorGrowsTheServer) {
  start();
  auto host = open_host();
  open_and_boot(*host);
  // ~1500 commands paced at 2 ms, never read: 36 kB of replies, more than the pty buffers.
  const auto u = float_bytes(1.0f);
  for (int i = 0; i < 1500; ++i) {
    host->write(u);
    std::this_thread::sleep_for(std::chrono::microseconds(2000));
  }
  // Drain what the pty kept, then the device still answers.
  while (!host->read(4096, 0.3).empty()) {
  }
  EXPECT_EQ(exchange(*host, 7.0f).control, 7.0f);
  server_->stop();
  const auto stats = server_->final_stats();
  EXPECT_GT(stats["tx_refused_by_host"].get<std::uint64_t>(), 0u) << stats.dump();
  EXPECT_EQ(stats["commands"].get<std::uint64_t>(), 1501u - stats["rx_dropped_overflow"].get<std::uint64_t>() / 4);
}

}  // namespace
}  // namespace hilbench::test
