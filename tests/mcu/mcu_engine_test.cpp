// The MCU engine's timing model, in process and exact: the cycle decomposition of docs/reference/aeroshield-mcu.md
// section 5 (wire time, poll delay, actuation, I²C read, ADC, reply bytes).
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "device/device.hpp"

namespace hilbench::test {
namespace {

// The AeroShield, built as serve builds it; `loop_jitter` empty: the device file's (uniform over its loop period).
struct Rig {
  explicit Rig(long baud, std::string loop_jitter = "fixed:0") {
    DeviceOptions o;
    o.boot_ms = 0;
    o.baud = baud;
    if (!loop_jitter.empty()) o.loop_jitter = std::move(loop_jitter);
    device = build_device(load_device_spec("aeroshield"), o);
    engine = &device->engine();
    engine->power_on(0);
    engine->run_until(std::numeric_limits<BenchNs>::max());
    boot_bytes = engine->take_scheduled();
  }
  std::vector<ScheduledByte> command(float u, BenchNs seen) {
    std::uint8_t b[4];
    std::memcpy(b, &u, 4);
    engine->receive(b, seen, seen);
    engine->run_until(std::numeric_limits<BenchNs>::max());
    return engine->take_scheduled();
  }
  std::unique_ptr<Device> device;
  McuEngine* engine = nullptr;
  std::vector<ScheduledByte> boot_bytes;
};

TEST(McuEngine, BootSendsBannerThenOnePacket) {
  Rig rig(250000);
  ASSERT_EQ(rig.boot_bytes.size(), 22u + 24u);
  std::string banner;
  for (std::size_t i = 0; i < 22; ++i) banner += static_cast<char>(rig.boot_bytes[i].value);
  EXPECT_EQ(banner, "--- MCU starting ---\r\n");
  EXPECT_TRUE(rig.boot_bytes.back().completes);
  for (std::size_t i = 1; i < rig.boot_bytes.size(); ++i) {
    EXPECT_EQ(rig.boot_bytes[i].release - rig.boot_bytes[i - 1].release, 40 * kNsPerUs) << "back to back at 250000 baud";
  }
}

TEST(McuEngine, CycleDecompositionAt250000Baud) {
  Rig rig(250000);
  const BenchNs seen = 10 * kNsPerMs;
  const auto reply = rig.command(20.0f, seen);
  ASSERT_EQ(reply.size(), 24u);
  // 4 bytes in (160 µs) + read 16 + actuate 32 + I²C 546.3 + ADC 112 + pack 15 + 24 bytes out (960 µs).
  EXPECT_EQ(reply.back().release - seen, from_us(160 + 16 + 32 + 546.3 + 112 + 15 + 960));
  EXPECT_EQ(reply.front().release - seen, from_us(160 + 16 + 32 + 546.3 + 112 + 15 + 40));
  EXPECT_EQ(rig.engine->counters().commands, 1u);
}

TEST(McuEngine, CycleAt115200MatchesTheSeedsMeasuredMean) {
  // Default loop polling (uniform over the 8 µs loop): the mean cycle is the seed's 3.156 ms (1.2.1).
  Rig rig(115200, "");
  double sum_us = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const BenchNs seen = (10 + 20 * i) * kNsPerMs;
    const auto reply = rig.command(20.0f, seen);
    sum_us += static_cast<double>(reply.back().release - seen) * 1e-3;
  }
  EXPECT_NEAR(sum_us / n, 3156.0, 3156.0 * 0.02);
  EXPECT_NEAR(sum_us / n, 3155.8, 1.0);
}

TEST(McuEngine, BytesBeforeSerialBeginAreDiscarded) {
  DeviceOptions o;
  o.boot_ms = 100;
  const auto device = build_device(load_device_spec("aeroshield"), o);
  McuEngine& engine = device->engine();
  engine.power_on(0);
  const std::uint8_t junk[6] = {1, 2, 3, 4, 5, 6};
  engine.receive(junk, 10 * kNsPerMs, 10 * kNsPerMs);
  engine.run_until(std::numeric_limits<BenchNs>::max());
  EXPECT_EQ(engine.counters().rx_discarded_boot, 6u);
  EXPECT_EQ(engine.counters().commands, 0u);
}

TEST(McuEngine, CalibrationZeroIsWhereThePendulumHangsAtBoot) {
  DeviceOptions o;
  o.boot_ms = 0;
  const auto device = build_device(load_device_spec("aeroshield"), o);
  // Swinging when the MCU boots: the zero is wherever the pendulum is at the calibration instant.
  device->plant().reset(0.0, std::vector<double>{0.4, 0.0, 0.0});
  McuEngine& engine = device->engine();
  engine.power_on(0);
  engine.run_until(std::numeric_limits<BenchNs>::max());
  ASSERT_FALSE(engine.last_telemetry().empty());
  float output = 1;
  std::memcpy(&output, engine.last_telemetry().data() + 4, 4);
  EXPECT_NEAR(output, 0.0f, 0.07f);
}

}  // namespace
}  // namespace hilbench::test
