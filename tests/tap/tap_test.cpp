// hilbench tap between a host and a "real device" that is another hilbench serve on its own pty (serve is
// a faithful device: reset on open, banner, boot packet, one reply per command, the speed the host set).
#include <gtest/gtest.h>

#include <termios.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include "core/termios_speed.hpp"
#include "core/text.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/run_process.hpp"
#include "support/temp_dir.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

// A record's column; of a serve record only the packets the host was sent (serve's power-on boot packet
// goes out before anyone opened the line).
std::vector<std::string> column(const CsvTable& t, const std::string& name) {
  std::vector<std::string> out;
  const std::size_t c = t.column(name), delivered = t.column("delivered");
  for (const auto& row : t.rows) {
    if (row[delivered] == "1") out.push_back(row[c]);
  }
  return out;
}

std::size_t count_inputs(const CsvTable& t, const std::string& kind) {
  std::size_t n = 0;
  for (const auto& [line, text] : t.comments) {
    if (text.find("\"kind\":\"" + kind + "\"") != std::string::npos) ++n;
  }
  return n;
}

// Reads the banner and the boot packet after an open.
std::vector<std::uint8_t> boot(SerialHost& host) {
  const std::string banner = host.read_line(10.0);
  EXPECT_EQ(banner, "--- MCU starting ---\r\n");
  std::vector<std::uint8_t> bytes(banner.begin(), banner.end());
  const auto packet = host.read(24, 10.0);
  bytes.insert(bytes.end(), packet.begin(), packet.end());
  return bytes;
}

TEST(Tap, BytesIdenticalAtBothEndsAndOneRowPerPacket) {
  TempDir dir;
  const std::string device_link = (dir / "device.tty").string(), host_link = (dir / "host.tty").string();
  const std::string device_record = (dir / "device.csv").string(), tap_record = (dir / "tap.csv").string();
  ServeProcess device({"--link", device_link, "--clock", "lockstep", "--ts", "0.01", "--baud", "auto", "--record", device_record});
  ServeProcess tap("tap", {"--device", device_link, "--link", host_link, "--record", tap_record});
  std::vector<std::uint8_t> sent, received;
  {
    SerialHost host(host_link, 250000);
    received = boot(host);
    std::mt19937_64 rng(19);
    for (int i = 0; i < 1000; ++i) {
      std::vector<std::uint8_t> command(4);
      for (auto& b : command) b = static_cast<std::uint8_t>(rng());
      host.write(command);
      sent.insert(sent.end(), command.begin(), command.end());
      const auto reply = host.read(24, 10.0);
      ASSERT_EQ(reply.size(), 24u) << "command " << i;
      received.insert(received.end(), reply.begin(), reply.end());
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(tap.stop(), 0) << tap.errors();
  ASSERT_EQ(device.stop(), 0) << device.errors();

  // The device saw exactly the host's bytes and the host exactly the device's.
  const CsvTable dev = read_csv(device_record);
  std::string dev_rx, dev_tx = hex(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>("--- MCU starting ---\r\n"), 22));
  for (const auto& cell : column(dev, "rx_hex")) dev_rx += cell;
  for (const auto& cell : column(dev, "tx_hex")) dev_tx += cell;
  EXPECT_EQ(dev_rx, hex(sent));
  EXPECT_EQ(dev_tx, hex(received));
  // The tap's record: one row per packet, the same bytes, decoded by the protocol, marked as a tap record.
  const CsvTable rec = read_csv(tap_record);
  ASSERT_EQ(rec.rows.size(), 1001u);
  EXPECT_EQ(tap.final_stats()["packets"], 1001);
  EXPECT_EQ(column(rec, "rx_hex"), column(dev, "rx_hex"));
  EXPECT_EQ(column(rec, "tx_hex"), column(dev, "tx_hex"));
  EXPECT_EQ(column(rec, "boot")[0], "1");
  EXPECT_EQ(column(rec, "time"), column(dev, "time"));
  ASSERT_FALSE(rec.comments.empty());
  EXPECT_NE(rec.comments.front().second.find("\"source\":\"tap\""), std::string::npos);
  // rerun refuses it, saying why.
  const ProcessResult rerun = run_hilbench({"rerun", tap_record});
  EXPECT_EQ(rerun.exit_code, 2);
  EXPECT_NE(rerun.err.find("a tap record"), std::string::npos) << rerun.err;
  EXPECT_NE(rerun.err.find("no engine journal"), std::string::npos) << rerun.err;
}

// Any device protocol: the Furuta's (a float in volts; 24-byte packets carrying two encoder counters)
// passes the same tap unchanged and is recorded decoded by its own layout (--plant names the device).
TEST(Tap, AnotherDevicesProtocolPassesAndIsDecodedByItsLayout) {
  TempDir dir;
  const std::string device_link = (dir / "device.tty").string(), host_link = (dir / "host.tty").string();
  const std::string device_record = (dir / "device.csv").string(), tap_record = (dir / "tap.csv").string();
  ServeProcess device({"--plant", "furuta-seed000", "--link", device_link, "--clock", "lockstep", "--ts", "0.01", "--record", device_record});
  ServeProcess tap("tap", {"--device", device_link, "--link", host_link, "--plant", "furuta-seed000", "--record", tap_record});
  {
    SerialHost host(host_link, 250000);
    boot(host);
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<float> volts(-2.5f, 2.5f);
    for (int i = 0; i < 200; ++i) {
      host.write_float(i < 100 ? 2.0f : volts(rng));  // a push first, so that the arm's counter moves
      ASSERT_EQ(host.read(24, 10.0).size(), 24u) << "command " << i;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(tap.stop(), 0) << tap.errors();
  ASSERT_EQ(device.stop(), 0) << device.errors();
  const CsvTable dev = read_csv(device_record), rec = read_csv(tap_record);
  ASSERT_EQ(rec.rows.size(), 201u);
  EXPECT_EQ(tap.final_stats()["packets"], 201);
  EXPECT_EQ(column(rec, "rx_hex"), column(dev, "rx_hex"));
  EXPECT_EQ(column(rec, "tx_hex"), column(dev, "tx_hex"));
  for (const char* field : {"theta_counts", "alpha_counts", "control"}) EXPECT_EQ(column(rec, field), column(dev, field)) << field;
  const auto theta = column(rec, "theta_counts");
  EXPECT_TRUE(std::any_of(theta.begin(), theta.end(), [](const std::string& c) { return c != "0"; })) << "the arm never turned";
}

TEST(Tap, HostSpeedAndOpenCloseReachTheDevice) {
  TempDir dir;
  const std::string device_link = (dir / "device.tty").string(), host_link = (dir / "host.tty").string();
  const std::string device_record = (dir / "device.csv").string();
  ServeProcess device({"--link", device_link, "--clock", "lockstep", "--ts", "0.01", "--baud", "auto", "--record", device_record});
  ServeProcess tap("tap", {"--device", device_link, "--link", host_link});
  for (long baud : {115200L, 230400L}) {
    SerialHost host(host_link, baud);
    boot(host);
    host.write_float(5.0f);
    EXPECT_EQ(host.read(24, 10.0).size(), 24u);
  }
  {
    // A speed change while open reaches the device too.
    SerialHost host(host_link, 115200);
    boot(host);
    ASSERT_TRUE(configure_raw(host.fd(), 250000));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    host.write_float(7.0f);
    EXPECT_EQ(host.read(24, 10.0).size(), 24u);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(tap.stop(), 0) << tap.errors();
  ASSERT_EQ(device.stop(), 0) << device.errors();
  const CsvTable dev = read_csv(device_record);
  EXPECT_EQ(count_inputs(dev, "open"), 3u);
  EXPECT_EQ(count_inputs(dev, "close"), 3u);
  std::string bauds;
  for (const auto& [line, text] : dev.comments) {
    if (text.find("\"kind\":\"baud\"") != std::string::npos) bauds += text.substr(text.find("\"baud\":") + 7, 6) + " ";
  }
  EXPECT_NE(bauds.find("115200"), std::string::npos) << bauds;
  EXPECT_NE(bauds.find("230400"), std::string::npos) << bauds;
  EXPECT_NE(bauds.find("250000"), std::string::npos) << bauds;
  EXPECT_EQ(tap.final_stats()["device_opens"], 3);
  EXPECT_EQ(tap.final_stats()["device_closes"], 3);
}

TEST(Tap, DeviceVanishingMidRunIsSaidAndTheRecordIsComplete) {
  TempDir dir;
  const std::string device_link = (dir / "device.tty").string(), host_link = (dir / "host.tty").string();
  const std::string tap_record = (dir / "tap.csv").string();
  auto device = std::make_unique<ServeProcess>(std::vector<std::string>{"--link", device_link, "--clock", "lockstep", "--ts", "0.01"});
  ServeProcess tap("tap", {"--device", device_link, "--link", host_link, "--record", tap_record});
  SerialHost host(host_link, 250000);
  boot(host);
  for (int i = 0; i < 20; ++i) {
    host.write_float(10.0f);
    ASSERT_EQ(host.read(24, 10.0).size(), 24u);
  }
  device->stop();
  device.reset();
  EXPECT_EQ(tap.stop(0, 20.0), 1) << tap.errors();  // no signal: it ends by itself
  EXPECT_NE(tap.errors().find("went away"), std::string::npos) << tap.errors();
  EXPECT_NE(tap.errors().find("after 21 packets"), std::string::npos) << tap.errors();
  EXPECT_EQ(read_csv(tap_record).rows.size(), 21u);
}

TEST(Tap, HostSpeedTheDeviceCannotTakeIsSaid) {
  TempDir dir;
  const std::string device_link = (dir / "device.tty").string(), host_link = (dir / "host.tty").string();
  const std::string tap_record = (dir / "tap.csv").string();
  ServeProcess device({"--link", device_link, "--clock", "lockstep", "--ts", "0.01"});
  ServeProcess tap("tap", {"--device", device_link, "--link", host_link, "--baud", "250000", "--record", tap_record});
  {
    SerialHost host(host_link, 250000);
    boot(host);
    ASSERT_TRUE(configure_raw(host.fd(), 9600));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    host.write_float(5.0f);
    EXPECT_EQ(host.read(24, 10.0).size(), 24u);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(tap.stop(), 0);
  EXPECT_NE(tap.errors().find("the host set 9600 baud, but the device takes only 250000"), std::string::npos) << tap.errors();
  EXPECT_EQ(tap.final_stats()["speed_mismatches"], 1);
  EXPECT_EQ(read_csv(tap_record).rows.size(), 2u);
}

TEST(Tap, BadInputIsOneLine) {
  TempDir dir;
  const ProcessResult r = run_hilbench({"tap", "--device", (dir / "none").string(), "--link", (dir / "l").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such device"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hilbench::test
