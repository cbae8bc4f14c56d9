// Lockstep determinism, recording, and the other transports (--attach on a socat pty pair, --tcp).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "serve_fixture.hpp"
#include "support/run_process.hpp"
#include "support/tcp_client.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

std::vector<std::uint8_t> lockstep_run(const TempDir& dir, const std::string& name, const std::string& seed) {
  ServeProcess server({"--link", (dir / name).string(), "--boot-ms", "2000", "--clock", "lockstep", "--ts", "0.02", "--seed",
                       seed, "--i2c-jitter", "normal:546.3:20", "--loop-jitter", "uniform:0:30", "--no-realtime"});
  SerialHost host(server.link(), 250000);
  std::vector<std::uint8_t> all;
  const std::string banner = host.read_line();
  all.insert(all.end(), banner.begin(), banner.end());
  auto boot = host.read(24);
  all.insert(all.end(), boot.begin(), boot.end());
  for (int i = 0; i < 300; ++i) {
    const float u = i < 150 ? 70.0f : 20.0f;
    host.write_float(u);
    const auto reply = host.read(24);
    all.insert(all.end(), reply.begin(), reply.end());
  }
  return all;
}

TEST(ServeLockstep, SameSeedSameBytesGiveIdenticalOutput) {
  TempDir dir;
  const auto a = lockstep_run(dir, "a.tty", "7");
  const auto b = lockstep_run(dir, "b.tty", "7");
  const auto c = lockstep_run(dir, "c.tty", "8");
  ASSERT_EQ(a.size(), 22u + 24u * 301u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c) << "a different seed draws different jitter";
  // Simulated time follows the host period: dt = 20 ms exactly, up to the 4 µs micros() steps and the
  // drawn loop jitter.
  for (int i = 2; i < 300; ++i) {
    const AeroPacket p = AeroPacket::decode(std::vector<std::uint8_t>(a.begin() + 22 + 24 * i, a.begin() + 22 + 24 * (i + 1)));
    ASSERT_NEAR(static_cast<double>(p.dt), 20000.0, 40.0);
  }
  const AeroPacket last = AeroPacket::decode(std::vector<std::uint8_t>(a.end() - 24, a.end()));
  EXPECT_GT(last.output, 1.0f) << "the 70 % phase lifted the pendulum";
}

TEST_F(ServeTest, RecordHasOneRowPerPacketAfterSigterm) {
  start({"--record", (dir_ / "rec.csv").string()});
  auto host = open_host();
  open_and_boot(*host);
  for (int i = 0; i < 250; ++i) exchange(*host, 30.0f);
  EXPECT_EQ(server_->stop(SIGTERM), 0);
  const CsvTable rec = read_csv(dir_ / "rec.csv");
  const auto stats = server_->final_stats();
  EXPECT_EQ(rec.rows.size(), stats["packets_built"].get<std::size_t>());
  const auto boot = rec.numeric_column("boot");
  EXPECT_EQ(std::count(boot.begin(), boot.end(), 0.0), 250);
  // Every telemetry field is there, and the true angle at the sensor instant.
  for (const char* col : {"rx_hex", "cmd_control", "pwm", "theta_true_rad", "omega_true_rad_s", "time", "output", "control",
                          "potentiometer", "control_time", "dt", "cmd_arrival_model_s", "cmd_seen_wall_s",
                          "reply_done_model_s", "reply_done_wall_s"}) {
    EXPECT_NO_THROW((void)rec.column(col)) << col;
  }
  EXPECT_EQ(rec.rows.back()[rec.column("rx_hex")], "0000f041");
  // A reply is never handed over before its modelled completion.
  const auto model = rec.numeric_column("reply_done_model_s");
  const auto wall = rec.numeric_column("reply_done_wall_s");
  for (std::size_t i = 2; i < model.size(); ++i) ASSERT_GE(wall[i], model[i] - 1e-9) << i;
}

TEST_F(ServeTest, RecordSurvivesSigint) {
  start({"--record", (dir_ / "rec.csv").string()});
  auto host = open_host();
  open_and_boot(*host);
  for (int i = 0; i < 20; ++i) exchange(*host, 30.0f);
  EXPECT_EQ(server_->stop(SIGINT), 0);
  const CsvTable rec = read_csv(dir_ / "rec.csv");
  EXPECT_EQ(rec.rows.size(), server_->final_stats()["packets_built"].get<std::size_t>());
  const auto boot = rec.numeric_column("boot");
  EXPECT_EQ(std::count(boot.begin(), boot.end(), 0.0), 20);
}

// socat linking two ptys: hilbench attaches to one end, the host opens the other. Killed on scope exit.
class SocatPair {
 public:
  SocatPair(const std::string& a, const std::string& b) {
    pid_ = fork();
    if (pid_ == 0) {
      execlp("socat", "socat", ("pty,raw,echo=0,link=" + a).c_str(), ("pty,raw,echo=0,link=" + b).c_str(), nullptr);
      _exit(127);
    }
    for (int i = 0; i < 300 && !(std::filesystem::exists(a) && std::filesystem::exists(b)); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ~SocatPair() {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
  SocatPair(const SocatPair&) = delete;
  SocatPair& operator=(const SocatPair&) = delete;

 private:
  pid_t pid_ = -1;
};

TEST(ServeAttach, ServesAnExistingTtyFromASocatPtyPair) {
  TempDir dir;
  const auto a = (dir / "device").string(), b = (dir / "host").string();
  SocatPair socat(a, b);
  ASSERT_TRUE(std::filesystem::exists(a) && std::filesystem::exists(b)) << "socat did not create its ptys";
  SerialHost host(b, 250000);  // open first: --attach cannot see the open, so it boots at start
  ServeProcess server({"--attach", a, "--boot-ms", "50", "--no-realtime"});
  EXPECT_NE(server.ready_line().find(a), std::string::npos);
  open_and_boot(host);
  for (int i = 0; i < 20; ++i) {
    host.write_float(12.5f);
    EXPECT_EQ(AeroPacket::decode(host.read(24)).control, 12.5f);
  }
  EXPECT_EQ(server.stop(), 0);
}

TEST(ServeTcp, OneClientAtATimeWithResetOnConnect) {
  ServeProcess server({"--tcp", "127.0.0.1:0", "--boot-ms", "50", "--no-realtime"});
  // "ready socket://127.0.0.1:PORT -> tcp (...)"
  const std::string link = server.link();
  ASSERT_EQ(link.rfind("socket://127.0.0.1:", 0), 0u) << link;
  const int port = port_of(link);
  ASSERT_GT(port, 0);
  for (int round = 0; round < 2; ++round) {
    TcpClient client(port);
    ASSERT_TRUE(client.connected());
    EXPECT_EQ(client.receive(22), "--- MCU starting ---\r\n");
    EXPECT_EQ(client.receive(24).size(), 24u);
    if (round == 0) {
      TcpClient second(port);  // refused while the first is connected: closed at once
      EXPECT_TRUE(second.closed_by_peer());
    }
    const float u = 33.0f;
    client.send(std::span(reinterpret_cast<const std::uint8_t*>(&u), 4));
    const std::string reply = client.receive(24);
    ASSERT_EQ(reply.size(), 24u);
    float echo = 0;
    std::memcpy(&echo, reply.data() + 8, 4);
    EXPECT_EQ(echo, 33.0f);
    client.close();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(server.stop(), 0);
}

TEST_F(ServeTest, BaudAutoFollowsTheHostsSetting) {
  start({"--baud", "auto", "--record", (dir_ / "rec.csv").string()});
  EXPECT_NE(server_->ready_line().find("auto, 250000 baud"), std::string::npos) << server_->ready_line();
  auto host = open_host(115200);
  open_and_boot(*host);
  exchange(*host, 10.0f);
  server_->stop();
  EXPECT_EQ(server_->final_stats()["baud"], 115200);
  // The reply's 24 bytes took 24 x 86.8 µs on the modelled wire.
  const CsvTable rec = read_csv(dir_ / "rec.csv");
  const auto done = rec.numeric_column("reply_done_model_s");
  const auto arrival = rec.numeric_column("cmd_arrival_model_s");
  EXPECT_NEAR((done.back() - arrival.back()) * 1e6, 3155.8 - 347.2, 10.0);
  EXPECT_EQ(server_->errors().find("warning"), std::string::npos);
}

TEST_F(ServeTest, AHostAtTheWrongBaudReadsGarbageAndIsWarnedOnce) {
  start();
  {
    // 115200 against the device's 250000: the banner and the boot packet arrive as other bytes (more of
    // them: each device bit is read as about half a host bit), as from a real UART.
    auto host = open_host(115200);
    const std::vector<std::uint8_t> got = host->read(200, 1.5);
    const std::string text(got.begin(), got.end());
    EXPECT_EQ(text.find("MCU starting"), std::string::npos) << text;
    EXPECT_FALSE(got.empty()) << "garbage, not silence";
    host->write_float(10.0f);
    (void)host->read(200, 0.3);
  }
  {
    // Reopened at the right speed: reset, clean banner and packets again.
    auto host = open_host(250000);
    open_and_boot(*host);
    exchange(*host, 10.0f);
  }
  server_->stop();
  const std::string& err = server_->errors();
  EXPECT_NE(err.find("warning: the host set 115200 baud but the device runs at 250000"), std::string::npos) << err;
  EXPECT_EQ(err.find("warning"), err.rfind("warning")) << "once";
  EXPECT_GT(server_->final_stats()["baud_garbled_bytes"].get<int>(), 24);
}

TEST(ServeCli, BadOptionsAreOneLineErrors) {
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"serve", "--clock", "fast"}, "--clock: expected real or lockstep"},
           {{"serve", "--baud", "12"}, "--baud: expected 300..4000000 or auto"},
           {{"serve", "--i2c-jitter", "gauss:1"}, "--i2c-jitter: 'gauss:1': unknown kind 'gauss'"},
           {{"serve", "--loop-jitter", "uniform:5"}, "--loop-jitter: 'uniform:5': uniform takes LO:HI"},
           {{"serve", "--plant", "segway"}, "unknown plant 'segway'"},
           {{"serve", "--link", "/", "--boot-ms", "1"}, "--link /: exists and is not a symlink"},
           {{"serve", "--attach", "/nonexistent/tty"}, "--attach /nonexistent/tty"},
           {{"serve", "--tcp", "127.0.0.1:99999"}, "--tcp: '99999' is not a port number"},
           {{"serve", "--rfc2217", "127.0.0.1:99999"}, "--rfc2217: '99999' is not a port number"},
           {{"serve", "--rfc2217", "not-an-ip:5000"}, "--rfc2217: 'not-an-ip' is not an IP address"},
           {{"serve", "--tcp", "127.0.0.1:0", "--rfc2217", "127.0.0.1:0"}, "--link, --attach, --tcp and --rfc2217 are alternatives"},
           {{"firmware", "--elf", "x.elf", "--role", "controller", "--rfc2217", "127.0.0.1:0"},
            "--rfc2217 serves the board's port: it needs --role device"},
           {{"serve", "--pwm", "wrap"}, "--pwm: expected saturate or avr"},
           {{"serve", "--plant", "balboa-seed002-firmware", "--clock", "lockstep", "--tcp", "127.0.0.1:0"},
            "--clock lockstep: protocol 'balboa-text' takes no commands"}}) {
    const ProcessResult r = run_hilbench(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace hilbench::test
