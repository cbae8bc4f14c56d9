// The emulated AeroShield over a real pty, as a host script sees it (docs/reference/aeroshield-mcu.md sections 1, 2).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "serve_fixture.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

TEST_F(ServeTest, ReadyLineNamesLinkSlavePlantAndBaud) {
  start();
  EXPECT_EQ(server_->ready_line().rfind("ready " + (dir_ / "dev.tty").string() + " -> /dev/pts/", 0), 0u) << server_->ready_line();
  EXPECT_NE(server_->ready_line().find("(aeroshield, 250000 baud)"), std::string::npos);
  EXPECT_EQ(std::filesystem::read_symlink(server_->link()).string(), server_->slave());
  EXPECT_EQ(server_->stop(), 0);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(server_->link()))) << "symlink removed at exit";
}

TEST_F(ServeTest, BannerThenOneBootPacket) {
  start();
  auto host = open_host();
  const AeroPacket boot = open_and_boot(*host);
  EXPECT_EQ(boot.control, 0.0f);
  EXPECT_EQ(boot.dt, 0u);
  EXPECT_EQ(boot.output, 0.0f) << "calibrated zero at rest";
  EXPECT_FLOAT_EQ(boot.potentiometer, 50.0f);
  EXPECT_EQ(boot.time % 4, 0u);
  EXPECT_GT(boot.control_time, boot.time);
  // Nothing more is sent unsolicited.
  EXPECT_TRUE(host->read(1, 0.2).empty());
}

TEST_F(ServeTest, EchoesOneThousandRandomBitPatternsExactly) {
  start();
  auto host = open_host();
  open_and_boot(*host);
  std::mt19937 rng(1234);
  std::vector<std::uint32_t> patterns{0x7fc00000u, 0x7fc12345u, 0x7f800001u, 0xffffffffu, 0x7f800000u, 0xff800000u, 0x80000000u};
  while (patterns.size() < 1000) patterns.push_back(rng());
  for (const std::uint32_t bits : patterns) {
    std::vector<std::uint8_t> b(4);
    std::memcpy(b.data(), &bits, 4);
    host->write(b);
    const auto reply = host->read(24);
    ASSERT_EQ(reply.size(), 24u);
    ASSERT_EQ(AeroPacket::decode(reply).control_bits, bits) << std::hex << bits;
  }
  server_->stop();
  const auto stats = server_->final_stats();
  EXPECT_EQ(stats["commands"], 1000);
  EXPECT_GE(stats["nonfinite_commands"].get<int>(), 5);
}

TEST_F(ServeTest, TimeAdvancesIn4usStepsAndDtIsTheDifference) {
  start();
  auto host = open_host();
  AeroPacket previous = open_and_boot(*host);
  for (int i = 0; i < 200; ++i) {
    const AeroPacket p = exchange(*host, 10.0f);
    ASSERT_EQ(p.time % 4, 0u);
    ASSERT_EQ(p.control_time % 4, 0u);
    ASSERT_GT(p.time, previous.time);
    ASSERT_EQ(p.dt, p.time - previous.time);
    // control_time follows the 4-byte read and the actuation: tens of microseconds after time.
    ASSERT_GE(p.control_time - p.time, 40u);
    ASSERT_LE(p.control_time - p.time, 60u);
    previous = p;
  }
}

TEST_F(ServeTest, MicrosWrapsAt32BitsAndDtStaysRight) {
  // setup() starts 120 ms before the wrap; boot takes 40 ms of it (50 ms boot, 10 ms bootloader).
  start({"--micros-start", std::to_string(4294967296LL - 120000)});
  auto host = open_host();
  AeroPacket previous = open_and_boot(*host);
  bool wrapped = false;
  for (int i = 0; i < 150; ++i) {
    const AeroPacket p = exchange(*host, 5.0f);
    if (p.time < previous.time) wrapped = true;
    ASSERT_EQ(p.dt, static_cast<std::uint32_t>(p.time - previous.time));
    ASSERT_LT(p.dt, 100000u) << "dt stays a cycle, across the wrap too";
    previous = p;
  }
  EXPECT_TRUE(wrapped);
}

TEST_F(ServeTest, ActuatorMapsPercentToPwmAndThrustMovesThePendulum) {
  start({"--record", (dir_ / "rec.csv").string()});
  auto host = open_host();
  open_and_boot(*host);
  AeroPacket p;
  for (int i = 0; i < 400; ++i) {  // ~0.8 s of 60 % thrust
    p = exchange(*host, 60.0f);
  }
  EXPECT_GT(p.output, 5.0f) << "the propeller lifts the pendulum";
  // The AS5600 steps of 270/4096 degrees.
  const double steps = p.output / (270.0 / 4096.0);
  EXPECT_NEAR(steps, std::round(steps), 1e-3);
  server_->stop();
  const CsvTable rec = read_csv(dir_ / "rec.csv");
  const auto pwm = rec.numeric_column("pwm");
  EXPECT_EQ(pwm.back(), 153.0);  // byte(60 * 2.55)
}

}  // namespace
}  // namespace hilbench::test
