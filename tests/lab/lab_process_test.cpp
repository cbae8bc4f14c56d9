// `hilbench lab` as a class uses it: real processes, real ptys, the lab's control channel. Mixed seats
// each answer their own protocol; requests reach only the seat they name; a student's token opens only
// their seat; a storm on one seat leaves the others' bytes exact; a stop completes every record, each of
// which then reruns identically.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>
#include <regex>
#include <string>

#include "device/device_spec.hpp"
#include "support/control_client.hpp"
#include "support/run_process.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

struct Lab {
  Lab(const TempDir& dir, nlohmann::json lab, const std::string& first_seat = "s01") {
    const auto file = dir / "lab.json";
    std::ofstream(file) << lab.dump(2);
    process = std::make_unique<ServeProcess>(ServeProcess::lab({file.string(), "--no-realtime"}, first_seat));
  }
  std::unique_ptr<ServeProcess> process;
};

nlohmann::json seat(const TempDir& dir, const std::string& name, const std::string& plant = "aeroshield") {
  return {{"name", name}, {"plant", plant}, {"link", (dir / (name + ".tty")).string()}, {"boot_ms", 50}};
}

std::vector<std::uint8_t> zero_command(const ProtocolSpec& p) { return std::vector<std::uint8_t>(p.command.size(), 0); }

TEST(Lab, MixedSeatsArePrintedAndEachAnswersItsOwnProtocol) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> seats{
      {"s01", "aeroshield"}, {"f01", "furuta-seed000"}, {"f02", "furuta-seed004"}, {"b01", "balboa-seed002"}};
  nlohmann::json lab = {{"control", "127.0.0.1:0"}, {"seats", nlohmann::json::array()}};
  for (const auto& [name, plant] : seats) lab["seats"].push_back(seat(dir, name, plant));
  Lab running(dir, lab);
  const ServeProcess& p = *running.process;
  ASSERT_EQ(p.seat_lines().size(), 4u);
  const std::regex line(R"(seat (\w+) (\S+) -> /dev/pts/\d+ \(([\w-]+), (\d+) baud\))");
  for (std::size_t i = 0; i < seats.size(); ++i) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(p.seat_lines()[i], m, line)) << p.seat_lines()[i];
    EXPECT_EQ(m[1], seats[i].first);
    EXPECT_EQ(m[2], (dir / (seats[i].first + ".tty")).string());
    EXPECT_EQ(m[3], seats[i].second);
  }
  EXPECT_EQ(p.lab_ready_line().rfind("ready lab 4 seats control 127.0.0.1:", 0), 0u) << p.lab_ready_line();

  for (const auto& [name, plant] : seats) {
    const ProtocolSpec protocol = load_device_spec(plant).protocol;
    SerialHost host((dir / (name + ".tty")).string(), protocol.baud);
    const std::vector<std::uint8_t> boot = host.read(protocol.banner.size() + protocol.telemetry.size(), 10.0);
    ASSERT_EQ(boot.size(), protocol.banner.size() + protocol.telemetry.size()) << name << ": banner and boot packet";
    EXPECT_EQ(std::string(boot.begin(), boot.begin() + static_cast<long>(protocol.banner.size())), protocol.banner) << name;
    for (int k = 0; k < 20; ++k) {
      host.write(zero_command(protocol));
      ASSERT_EQ(host.read(protocol.telemetry.size(), 5.0).size(), protocol.telemetry.size()) << name << " command " << k;
    }
  }
}

TEST(Lab, RequestsNameTheirSeatAndAStudentsTokenOpensOnlyTheirs) {
  TempDir dir;
  nlohmann::json lab = {{"control", "127.0.0.1:0"}, {"token", "teacher"}, {"seats", {seat(dir, "s01"), seat(dir, "s02")}}};
  lab["seats"][0]["token"] = "alice";
  lab["seats"][1]["token"] = "bob";
  Lab running(dir, lab);
  ControlClient control(control_port(running.process->lab_ready_line()));
  const auto tap = [&](const std::string& seat_name, const std::string& token) {
    return control.request_json({{"seat", seat_name}, {"cmd", "tap"}, {"dtheta", 2.0}, {"token", token}});
  };
  const nlohmann::json own = tap("s02", "bob");
  EXPECT_TRUE(own.at("ok")) << own;
  EXPECT_EQ(own.at("seat"), "s02");
  EXPECT_DOUBLE_EQ(own.at("velocity_after").get<double>() - own.at("velocity_before").get<double>(), 2.0);
  const nlohmann::json other = tap("s01", "bob");
  EXPECT_FALSE(other.at("ok"));
  EXPECT_EQ(other.at("error"), "refused: this token does not open seat s01");
  EXPECT_TRUE(tap("s01", "teacher").at("ok")) << "the teacher's token opens every seat";
  EXPECT_EQ(control.request_json({{"seat", "s01"}, {"cmd", "state"}}).at("error"), "refused: missing token");
  EXPECT_EQ(control.request_json({{"cmd", "seats"}, {"token", "alice"}}).at("error"), "refused: this token opens one seat; say which (\"seat\")");
  const nlohmann::json unknown = control.request_json({{"seat", "s09"}, {"cmd", "state"}, {"token", "teacher"}});
  EXPECT_EQ(unknown.at("error"), "seat: unknown seat 's09' (seats: s01, s02)");

  // Only s02's plant was tapped by bob; the teacher's tap moved s01.
  const nlohmann::json s1 = control.request_json({{"seat", "s01"}, {"cmd", "state"}, {"token", "alice"}});
  const nlohmann::json s2 = control.request_json({{"seat", "s02"}, {"cmd", "state"}, {"token", "bob"}});
  ASSERT_TRUE(s1.at("ok")) << s1;
  ASSERT_TRUE(s2.at("ok")) << s2;
  const nlohmann::json list = control.request_json({{"cmd", "seats"}, {"token", "teacher"}});
  ASSERT_EQ(list.at("seats").size(), 2u);
  EXPECT_FALSE(list.at("seats")[0].at("connected"));

  EXPECT_EQ(running.process->stop(), 0);
  const std::string out = running.process->output();
  const auto at = out.rfind("stopped ");
  ASSERT_NE(at, std::string::npos);
  const nlohmann::json stats = nlohmann::json::parse(out.substr(at + 8));
  EXPECT_EQ(stats.at("lab").at("control_refused"), 3u);
  EXPECT_TRUE(stats.at("seats").contains("s01"));
  EXPECT_TRUE(stats.at("seats").contains("s02"));
}

TEST(Lab, AGarbageAndReopenStormOnOneSeatLeavesTheOthersBytesExact) {
  TempDir dir;
  nlohmann::json lab = {{"control", "127.0.0.1:0"}, {"seats", {seat(dir, "s01"), seat(dir, "s02"), seat(dir, "s03")}}};
  Lab running(dir, lab);
  ControlClient control(control_port(running.process->lab_ready_line()));
  SerialHost a((dir / "s01.tty").string(), 250000), c((dir / "s03.tty").string(), 250000);
  (void)open_and_boot(a);
  (void)open_and_boot(c);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int k = 0; k < 300; ++k) {
    if (k % 30 == 0) {
      // s02: opened, flooded with random bytes, closed again; and a garbage burst by the control channel.
      SerialHost storm((dir / "s02.tty").string(), 250000);
      std::vector<std::uint8_t> junk(512);
      for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng));
      storm.write(junk);
      EXPECT_TRUE(control.request_json({{"seat", "s02"}, {"cmd", "fault"}, {"name", "garbage"}, {"bytes", 64}}).at("ok"));
    }
    for (SerialHost* host : {&a, &c}) {
      const float u = static_cast<float>(k % 100);
      host->write_float(u);
      const std::vector<std::uint8_t> reply = host->read(24, 5.0);
      ASSERT_EQ(reply.size(), 24u) << "command " << k;
      EXPECT_EQ(AeroPacket::decode(reply).control, u) << "command " << k << ": the echo is the command, bit for bit";
    }
  }
  EXPECT_EQ(running.process->stop(), 0);
  const nlohmann::json stats = nlohmann::json::parse(running.process->output().substr(running.process->output().rfind("stopped ") + 8));
  for (const char* quiet : {"s01", "s03"}) {
    const auto& s = stats.at("seats").at(quiet);
    EXPECT_EQ(s.at("framing_suspect"), 0u) << quiet;
    EXPECT_EQ(s.at("rx_dropped_overflow"), 0u) << quiet;
    EXPECT_EQ(s.at("commands"), 300u) << quiet;
  }
  EXPECT_GT(stats.at("seats").at("s02").at("rx_bytes").get<std::uint64_t>(), 0u);
}

TEST(Lab, AStopCompletesEveryRecordAndEachRerunsIdentically) {
  TempDir dir;
  nlohmann::json lab = {{"seats", {seat(dir, "s01"), seat(dir, "s02"), seat(dir, "s03")}}};
  for (auto& s : lab["seats"]) s["record"] = (dir / (s.at("name").get<std::string>() + ".csv")).string();
  Lab running(dir, lab);
  {
    SerialHost a((dir / "s01.tty").string(), 250000), b((dir / "s02.tty").string(), 250000);
    (void)open_and_boot(a);
    (void)open_and_boot(b);
    for (int k = 0; k < 50; ++k) {
      a.write_float(30.0f);
      b.write_float(60.0f);
      ASSERT_EQ(a.read(24).size(), 24u);
      ASSERT_EQ(b.read(24).size(), 24u);
    }
  }
  EXPECT_EQ(running.process->stop(2 /* SIGINT */), 0);
  const nlohmann::json stats = nlohmann::json::parse(running.process->output().substr(running.process->output().rfind("stopped ") + 8));
  for (const char* name : {"s01", "s02", "s03"}) {
    const auto& s = stats.at("seats").at(name);
    EXPECT_EQ(s.at("record_rows"), s.at("packets_built")) << name << ": every packet built has its row";
    const ProcessResult rerun = run_hilbench({"rerun", (dir / (std::string(name) + ".csv")).string()});
    EXPECT_EQ(rerun.exit_code, 0) << name << ": " << rerun.out << rerun.err;
  }
  EXPECT_EQ(stats.at("seats").at("s01").at("commands"), 50u);
  EXPECT_EQ(stats.at("seats").at("s03").at("commands"), 0u);
}

}  // namespace
}  // namespace hilbench::test
