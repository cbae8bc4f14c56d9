// `hilbench serve --plant balboa-seed002` over a real pty, and the binary protocol in-process: the
// command's two int16 wheel speeds, the echo, counters zeroed at boot, the LSM6 registers. The pty test
// is a C++ host closing the report's balancing loop (clients/cpp/controllers/balboa_rocky_host.hpp: the
// sketch's controller fed by the host's own gyro integration) over the binary protocol in real time.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "device/device_spec.hpp"
#include "plant/plant_definition.hpp"
#include "protocol/packet_layout.hpp"
#include "serve/balboa_rocky_host.hpp"
#include "serve/serve_session.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::test {
namespace {

struct BalboaPacket {
  std::uint32_t time = 0, control_time = 0, dt = 0;
  std::int32_t left = 0, right = 0;
  std::int16_t cmd_left = 0, cmd_right = 0;
  std::int16_t g[3]{}, a[3]{};
  static BalboaPacket decode(const std::vector<std::uint8_t>& b) {
    BalboaPacket p;
    EXPECT_EQ(b.size(), 36u);
    if (b.size() != 36) return p;
    std::memcpy(&p.time, &b[0], 4);
    std::memcpy(&p.left, &b[4], 4);
    std::memcpy(&p.right, &b[8], 4);
    std::memcpy(&p.cmd_left, &b[12], 2);
    std::memcpy(&p.cmd_right, &b[14], 2);
    std::memcpy(p.g, &b[16], 6);
    std::memcpy(p.a, &b[22], 6);
    std::memcpy(&p.control_time, &b[28], 4);
    std::memcpy(&p.dt, &b[32], 4);
    return p;
  }
};

std::vector<std::uint8_t> wheel_command(std::int16_t left, std::int16_t right) {
  std::vector<std::uint8_t> b(4);
  std::memcpy(b.data(), &left, 2);
  std::memcpy(b.data() + 2, &right, 2);
  return b;
}

TEST(BalboaBinary, CommandEchoCountersAndImuInLockstep) {
  ServeOptions options;
  options.plant = "balboa-seed002";
  options.clock = ClockMode::lockstep;
  options.ts_s = 0.01;
  options.realtime = false;
  boost::asio::io_context io;
  auto transport = std::make_unique<MemoryTransport>(1 << 16);
  MemoryTransport* line = transport.get();
  ServeSession session(io, options, std::move(transport));
  (void)session.start();
  line->host_open(0);
  const auto boot = line->host_take();
  const std::string banner = "--- MCU starting ---\r\n";
  ASSERT_EQ(boot.size(), banner.size() + 36);
  const BalboaPacket first = BalboaPacket::decode({boot.end() - 36, boot.end()});
  EXPECT_EQ(first.left, 0);
  EXPECT_EQ(first.dt, 0u);
  // Upright at rest: a_x ≈ g·cos(0.262), a_z ≈ g·sin(0.262) at 0.061 mg/LSB; gyro y = the 1.5 dps bias.
  EXPECT_NEAR(first.a[0], 9.81 / 9.80665 * std::cos(0.262) / 0.061e-3, 200);
  EXPECT_NEAR(first.a[2], 9.81 / 9.80665 * std::sin(0.262) / 0.061e-3, 200);
  EXPECT_NEAR(first.g[1], 1.5 / 0.035, 15);
  // 0.5 s of full forward speed on both wheels: 0.63 m/s → ~0.28 m = ~2200 counts; the echo is raw,
  // the command beyond ±300 is clamped by the firmware.
  BalboaPacket p;
  for (int i = 0; i < 50; ++i) {
    line->host_write(wheel_command(1000, 300), 0);
    p = BalboaPacket::decode(line->host_take());
  }
  EXPECT_EQ(p.cmd_left, 1000);
  EXPECT_EQ(p.cmd_right, 300);
  EXPECT_EQ(p.dt, 10000u);
  const double metres = p.left * std::numbers::pi * 0.08 / 1950.0;
  EXPECT_GT(metres, 0.25);
  EXPECT_LT(metres, 0.30);
  EXPECT_NEAR(p.left, p.right, 20) << "both clamped to 300; alpha differs slightly";
  session.stop();
}

TEST(BalboaBinary, CppHostClosesTheReportsLoopOverAPtyInRealTime) {
  TempDir dir;
  ServeProcess server({"--plant", "balboa-seed002", "--link", (dir / "rocky.tty").string(), "--boot-ms", "100",
                       "--no-realtime", "--control", "127.0.0.1:0", "--seed", "3"});
  ControlClient control(control_port(server.ready_line()));
  SerialHost host(server.link(), 250000);
  EXPECT_EQ(host.read_line(5.0), "--- MCU starting ---\r\n");
  std::vector<std::uint8_t> packet = host.read(36, 5.0);
  ASSERT_EQ(packet.size(), 36u) << "boot packet";
  const ProtocolSpec protocol = load_device_spec("balboa-seed002").protocol;
  BalboaPacketHost balboa(protocol.telemetry, protocol.command);  // the sketch's tuned gains
  const controllers::BalboaRockyHost& rocky = balboa.rocky;
  using clock = std::chrono::steady_clock;
  auto next = clock::now();
  double max_tilt_caught = 0;
  int cycles = 0, late = 0, armed_cycle = -1, trip_cycle = -1;
  bool tapped = false;
  for (; cycles < 1100; ++cycles) {  // 11 s: calibration and arming, then the loop (tripped or not)
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
    const auto command = balboa.step(packet);
    host.write(std::vector<std::uint8_t>(command.begin(), command.end()));
    packet = host.read(36, 2.0);
    ASSERT_EQ(packet.size(), 36u) << "cycle " << cycles;
    if (clock::now() > next + std::chrono::milliseconds(8)) ++late;
    if (armed_cycle < 0 && rocky.arms() > 0) armed_cycle = cycles;
    if (trip_cycle < 0 && rocky.trips() > 0) trip_cycle = cycles;
    if (!tapped && rocky.arms() > 0) {
      // A small push once the loop runs: the tilt starts moving at 0.1 rad/s.
      EXPECT_EQ(control.request(R"({"cmd":"tap","dtheta":0.1})")["ok"], true);
      tapped = true;
    }
    if (armed_cycle >= 0 && cycles < armed_cycle + 100 && cycles % 5 == 0) {
      const auto state = control.request(R"({"cmd":"state"})");
      max_tilt_caught = std::max(max_tilt_caught, std::abs(state["plant"]["states"]["tilt_rad"].get<double>()));
    }
  }
  const double up_s = trip_cycle < 0 ? 10.0 : (trip_cycle - armed_cycle) * 0.01;
  std::cout << "[balboa] pty host: " << cycles << " cycles, armed at cycle " << armed_cycle << ", trips " << rocky.trips()
            << " (up " << up_s << " s), max |tilt| in the first second " << max_tilt_caught << " rad, late cycles "
            << late << "\n";
  // The loop was closed for the whole run, in real time, one packet per command.
  EXPECT_EQ(cycles, 1100);
  EXPECT_EQ(rocky.arms(), 1);
  EXPECT_TRUE(tapped);
  EXPECT_GE(armed_cycle, 130);  // 100 calibration cycles, then > 30 updates inside +-0.1 rad
  EXPECT_LE(armed_cycle, 140);
  // As in-process (balboa_text_firmware_test): the push is caught, then the report's slow mode diverges.
  EXPECT_LT(max_tilt_caught, 0.1);
  EXPECT_GT(up_s, 1.0);
  EXPECT_EQ(server.stop(), 0);
}

}  // namespace
}  // namespace hilbench::test
