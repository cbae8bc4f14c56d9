// Each fault visibly changes what the host receives, in the documented way.
#include <cmath>
#include <cstring>
#include <numeric>
#include <thread>

#include "serve_fixture.hpp"
#include "support/control_client.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

class FaultTest : public ServeTest {
 protected:
  void boot(std::vector<std::string> extra = {}) {
    extra.insert(extra.end(), {"--control", "127.0.0.1:0", "--record", (dir_ / "rec.csv").string()});
    start(extra);
    control_ = std::make_unique<ControlClient>(control_port(server_->ready_line()));
    host_ = open_host();
    open_and_boot(*host_);
  }
  void fault(const std::string& json) {
    const auto r = control_->request(json);
    ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
  }
  std::vector<float> outputs(int n, float u) {
    std::vector<float> out;
    for (int i = 0; i < n; ++i) out.push_back(exchange(*host_, u).output);
    return out;
  }
  std::unique_ptr<ControlClient> control_;
  std::unique_ptr<SerialHost> host_;
};

double sd(const std::vector<float>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double s = 0;
  for (float x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

TEST_F(FaultTest, StuckSensorHoldsItsReadingWhileThePendulumMoves) {
  boot();
  fault(R"({"cmd":"fault","name":"sensor_stuck"})");
  const auto stuck = outputs(300, 80.0f);
  for (float o : stuck) ASSERT_EQ(o, stuck.front());
  const double theta = control_->request(R"({"cmd":"state"})")["plant"]["states"]["theta_rad"].get<double>();
  EXPECT_GT(theta, 0.1) << "the pendulum did move";
  fault(R"({"cmd":"clear","name":"sensor_stuck"})");
  EXPECT_GT(exchange(*host_, 80.0f).output, 5.0f);
}

TEST_F(FaultTest, NoiseHasTheRequestedStandardDeviation) {
  boot();
  fault(R"({"cmd":"fault","name":"sensor_noise","sd_deg":1.0})");
  const auto noisy = outputs(600, 0.0f);  // at rest: the spread is the noise (plus 0.066° steps)
  EXPECT_NEAR(sd(noisy), 1.0, 0.2);
}

TEST_F(FaultTest, OffsetShiftsTheReadingFromTheCommandLineToo) {
  boot({"--fault", "sensor_offset:deg=10"});
  EXPECT_NEAR(exchange(*host_, 0.0f).output, 10.0f, 0.07f);
  fault(R"({"cmd":"clear","name":"sensor_offset"})");
  EXPECT_NEAR(exchange(*host_, 0.0f).output, 0.0f, 0.07f);
}

TEST_F(FaultTest, I2cFailureReportsTheLibrarysValue) {
  boot();
  const int at_boot = control_->request(R"({"cmd":"state"})")["mcu"]["firmware"]["angle_at_boot"].get<int>();
  fault(R"({"cmd":"fault","name":"i2c_failure"})");
  const float expected = static_cast<float>((4095 - at_boot) * 360.0 * 3072.0 / (4096.0 * 4096.0));
  EXPECT_NEAR(exchange(*host_, 0.0f).output, expected, 1e-3f);
}

TEST_F(FaultTest, MagnetLostClearsTheDetectBitAndHoldsTheAngle) {
  boot();
  fault(R"({"cmd":"fault","name":"magnet_lost"})");
  const auto held = outputs(200, 80.0f);
  for (float o : held) ASSERT_EQ(o, held.front());
  const int status = control_->request(R"({"cmd":"state"})")["mcu"]["firmware"]["as5600_status"].get<int>();
  EXPECT_EQ(status & 0x20, 0) << "MD cleared";
  EXPECT_NE(status & 0x10, 0) << "ML set";
}

TEST_F(FaultTest, DeadMotorAndStuckPwm) {
  boot();
  fault(R"({"cmd":"fault","name":"thrust_scale","scale":0})");
  const auto dead = outputs(200, 100.0f);
  EXPECT_NEAR(dead.back(), 0.0f, 0.07f) << "no thrust";
  fault(R"({"cmd":"clear","name":"thrust_scale"})");
  fault(R"({"cmd":"fault","name":"pwm_stuck","value":100})");
  exchange(*host_, 0.0f);
  exchange(*host_, 100.0f);
  server_->stop();
  const CsvTable rec = read_csv(dir_ / "rec.csv");
  const auto pwm = rec.numeric_column("pwm");
  EXPECT_EQ(pwm[pwm.size() - 1], 100.0);
  EXPECT_EQ(pwm[pwm.size() - 2], 100.0);
}

TEST_F(FaultTest, TxDropRateIsWithinStatisticalBounds) {
  boot();
  fault(R"({"cmd":"fault","name":"tx_drop","p":0.05})");
  std::size_t received = 0;
  const int packets = 500;
  for (int i = 0; i < packets; ++i) {
    host_->write_float(1.0f);
    received += host_->read(4096, 0.003).size();  // whatever arrives within 3 ms
  }
  received += host_->read(4096, 0.2).size();
  const double sent = 24.0 * packets, lost = sent - static_cast<double>(received);
  const double sigma = std::sqrt(sent * 0.05 * 0.95);
  EXPECT_NEAR(lost, sent * 0.05, 4 * sigma) << "lost " << lost << " of " << sent;
}

TEST_F(FaultTest, RxCorruptionFlipsOneBitPerByte) {
  boot();
  fault(R"({"cmd":"fault","name":"rx_corrupt","p":1})");
  for (int i = 0; i < 50; ++i) {
    const float u = 12.25f;
    std::uint32_t sent = 0;
    std::memcpy(&sent, &u, 4);
    const AeroPacket p = exchange(*host_, u);
    EXPECT_EQ(__builtin_popcount(p.control_bits ^ sent), 4) << "one flipped bit in each of the 4 bytes";
  }
}

TEST_F(FaultTest, GarbageBurstShiftsTheFraming) {
  boot();
  fault(R"({"cmd":"fault","name":"garbage","bytes":3})");
  EXPECT_NE(exchange(*host_, 10.0f).control, 10.0f) << "three junk bytes ahead of the command";
  server_->stop();
  EXPECT_EQ(server_->final_stats()["rx_bytes"], 3 + 4);
}

TEST_F(FaultTest, TimingFaultsStretchTheCycle) {
  boot({"--loop-jitter", "fixed:0"});
  exchange(*host_, 1.0f);
  fault(R"({"cmd":"fault","name":"i2c_delay","spec":"fixed:2000"})");
  exchange(*host_, 1.0f);
  fault(R"({"cmd":"fault","name":"loop_jitter","spec":"fixed:500"})");
  exchange(*host_, 1.0f);
  fault(R"({"cmd":"fault","name":"reply_delay","spec":"fixed:3000"})");
  exchange(*host_, 1.0f);
  server_->stop();
  const CsvTable rec = read_csv(dir_ / "rec.csv");
  const auto done = rec.numeric_column("reply_done_model_s"), arrival = rec.numeric_column("cmd_arrival_model_s");
  const auto us = [&](std::size_t from_end) { return (done[done.size() - from_end] - arrival[arrival.size() - from_end]) * 1e6; };
  const double base = 16 + 32 + 546.3 + 112 + 15 + 960;
  EXPECT_NEAR(us(4), base, 0.01);
  EXPECT_NEAR(us(3), base - 546.3 + 2000, 0.01);
  EXPECT_NEAR(us(2), base - 546.3 + 2000 + 500, 0.01);
  // reply_delay acts on the wire after the MCU: the record's model times are the MCU's.
  EXPECT_NEAR(us(1), base - 546.3 + 2000 + 500, 0.01);
}

TEST_F(FaultTest, BadFaultRequestsNameTheProblem) {
  boot();
  for (const auto& [line, message] : std::vector<std::pair<std::string, std::string>>{
           {R"({"cmd":"fault","name":"gremlin"})", "unknown fault 'gremlin'"},
           {R"({"cmd":"fault"})", "fault.name: expected the fault's name"},
           {R"({"cmd":"fault","name":"sensor_noise","sd":1})", "fault sensor_noise.sd: unknown parameter (known: sd_deg)"},
           {R"({"cmd":"fault","name":"tx_drop","p":2})", "fault tx_drop.p: 2 is out of range [0, 1]"},
           {R"({"cmd":"fault","name":"i2c_delay"})", "fault i2c_delay.spec: missing key"},
           {R"({"cmd":"fault","name":"i2c_delay","spec":"slow"})", "unknown kind 'slow'"},
           {R"({"cmd":"clear","name":"gremlin"})", "unknown fault 'gremlin'"}}) {
    const auto r = control_->request(line);
    EXPECT_FALSE(r["ok"].get<bool>());
    EXPECT_NE(r["error"].get<std::string>().find(message), std::string::npos) << r.dump();
  }
}

TEST(FaultReplay, SameSeedSameFaultyBytesInLockstep) {
  const auto run = [](const std::string& seed) {
    TempDir dir;
    ServeProcess server({"--link", (dir / "l.tty").string(), "--boot-ms", "10", "--clock", "lockstep", "--seed", seed,
                         "--no-realtime", "--fault", "sensor_noise:sd_deg=2", "--fault", "rx_corrupt:p=0.2"});
    SerialHost host(server.link(), 250000);
    open_and_boot(host);
    std::vector<std::uint8_t> all;
    for (int i = 0; i < 200; ++i) {
      host.write_float(30.0f);
      const auto r = host.read(24);
      all.insert(all.end(), r.begin(), r.end());
    }
    return all;
  };
  const auto a = run("5"), b = run("5"), c = run("6");
  EXPECT_EQ(a.size(), 24u * 200u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace hilbench::test
