// The rotary-pendulum MCU (encoder_motor firmware) served in-process: counters zeroed at boot, counts
// following the plant's shaft angles at the sensor instant, the command echoed raw and applied in volts.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "core/fixtures_path.hpp"
#include "serve/serve_session.hpp"
#include "support/temp_dir.hpp"
#include "transport/memory_transport.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

struct FurutaPacket {
  std::uint32_t time, control_time, dt;
  std::int32_t theta_counts, alpha_counts;
  float control;
  std::uint32_t control_bits;
  static FurutaPacket decode(const std::vector<std::uint8_t>& b) {
    EXPECT_EQ(b.size(), 24u);
    FurutaPacket p{};
    if (b.size() != 24) return p;
    std::memcpy(&p.time, &b[0], 4);
    std::memcpy(&p.theta_counts, &b[4], 4);
    std::memcpy(&p.alpha_counts, &b[8], 4);
    std::memcpy(&p.control, &b[12], 4);
    std::memcpy(&p.control_bits, &b[12], 4);
    std::memcpy(&p.control_time, &b[16], 4);
    std::memcpy(&p.dt, &b[20], 4);
    return p;
  }
};

class EncoderMotorDevice : public ::testing::Test {
 protected:
  void SetUp() override {
    // The furuta-seed000 preset served with the rotary-pendulum protocol.
    nlohmann::json plant;
    std::ifstream(locate_fixture("plant", "plants", "furuta-seed000").file) >> plant;
    plant["device"] = "furuta";
    std::ofstream(dir_ / "furuta.json") << plant.dump();
    ServeOptions options;
    options.plant = (dir_ / "furuta.json").string();
    options.clock = ClockMode::lockstep;
    options.ts_s = 0.01;
    options.realtime = false;
    options.record = (dir_ / "rec.csv").string();
    auto transport = std::make_unique<MemoryTransport>();
    line_ = transport.get();
    session_ = std::make_unique<ServeSession>(io_, options, std::move(transport));
    (void)session_->start();
    line_->host_open(0);
    boot_ = line_->host_take();
  }
  FurutaPacket command(float volts) {
    std::uint8_t b[4];
    std::memcpy(b, &volts, 4);
    line_->host_write(b, 0);
    return FurutaPacket::decode(line_->host_take());
  }

  TempDir dir_;
  boost::asio::io_context io_;
  MemoryTransport* line_ = nullptr;
  std::unique_ptr<ServeSession> session_;
  std::vector<std::uint8_t> boot_;
};

TEST_F(EncoderMotorDevice, BootsWithZeroedCountersAndTheFamilyBanner) {
  const std::string banner = "--- MCU starting ---\r\n";
  ASSERT_EQ(boot_.size(), banner.size() + 24);
  EXPECT_EQ(std::string(boot_.begin(), boot_.begin() + static_cast<long>(banner.size())), banner);
  const FurutaPacket p = FurutaPacket::decode({boot_.end() - 24, boot_.end()});
  EXPECT_EQ(p.theta_counts, 0);
  EXPECT_EQ(p.alpha_counts, 0);
  EXPECT_EQ(p.dt, 0u);
}

TEST_F(EncoderMotorDevice, CountsFollowTheShaftsAndTheEchoIsRaw) {
  std::int32_t last_theta = 0;
  for (int i = 0; i < 100; ++i) {
    const FurutaPacket p = command(1.5f);
    EXPECT_EQ(p.control, 1.5f);
    last_theta = p.theta_counts;
  }
  EXPECT_GT(last_theta, 50) << "1.5 V turns the arm forward";
  // A NaN command drives nothing and is echoed bit for bit.
  const std::uint32_t nan_bits = 0x7fc00123u;
  float nan;
  std::memcpy(&nan, &nan_bits, 4);
  EXPECT_EQ(command(nan).control_bits, nan_bits);
  EXPECT_EQ(session_->stats_json()["nonfinite_commands"], 1);
  session_->stop();
  // Each packet's counts are the record's true angles at the sensor instant, quantised at 8000 and 4800
  // counts per turn from the angles at boot.
  const CsvTable rec = read_csv(dir_ / "rec.csv");
  const auto theta = rec.numeric_column("theta_rad_true");
  const auto alpha = rec.numeric_column("alpha_rad_true");
  const auto theta_counts = rec.numeric_column("theta_counts");
  const auto alpha_counts = rec.numeric_column("alpha_counts");
  const auto applied = rec.numeric_column("applied_v_cmd");
  // Rows: the boot at power-on (no host yet), the boot when the host opened, 101 commands.
  ASSERT_EQ(theta.size(), 103u);
  EXPECT_EQ(rec.numeric_column("boot")[1], 1.0);
  for (std::size_t i = 1; i < theta.size(); ++i) {
    EXPECT_EQ(theta_counts[i], std::floor((theta[i] - theta[1]) / (2 * std::numbers::pi) * 8000)) << i;
    EXPECT_EQ(alpha_counts[i], std::floor((alpha[i] - alpha[1]) / (2 * std::numbers::pi) * 4800)) << i;
  }
  EXPECT_EQ(applied[50], 1.5);
  EXPECT_EQ(applied.back(), 0.0) << "NaN -> 0 V";
}

}  // namespace
}  // namespace hilbench::test
