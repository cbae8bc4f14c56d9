// The lab's dashboard, server side, against a real `hilbench lab --http` process: "/" is the lab's grid
// page (not the device page), /info lists every seat with its own dashboard's URL (each seat gets one
// automatically and that URL serves the seat's device page), and the /ws frames carry every seat —
// connected or not, its angle (and a Furuta's arm), the host's last command and the seat's counters.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include "replay_process.hpp"
#include "support/run_process.hpp"
#include "support/serial_host.hpp"
#include "support/temp_dir.hpp"
#include "web_client.hpp"

namespace hilbench::test {
namespace {

std::string lab_source_file(const std::string& relative) {
  std::ifstream in(source_dir() + "/" + relative, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The port of an "http://HOST:PORT/" URL; 0 if it is not one.
int dashboard_url_port(const std::string& url) {
  std::smatch m;
  static const std::regex pattern(R"(^http://127\.0\.0\.1:(\d+)/$)");
  return std::regex_match(url, m, pattern) ? std::stoi(m[1]) : 0;
}

// A port free now (bound, read, released): for a seat whose file places its own dashboard.
int free_local_port() {
  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor a(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
  return a.local_endpoint().port();
}

// A frame's entry for `seat`, or null.
nlohmann::json frame_seat(const nlohmann::json& frame, const std::string& seat) {
  for (const auto& s : frame.at("seats")) {
    if (s.at("seat") == seat) return s;
  }
  return nullptr;
}

class LabDashboardTest : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& args) {
    std::vector<std::string> all = args;
    for (const char* a : {"--http", "127.0.0.1:0", "--control", "127.0.0.1:0", "--no-realtime"}) all.emplace_back(a);
    lab_ = std::make_unique<ReplayProcess>(all, 20.0, "lab", "ready lab ");
    port_ = http_port(lab_->ready_line());
  }
  void start_seats(int n) {
    start({"--seats", std::to_string(n), "--boot-ms", "100", "--link-dir", dir_.path().string()});
  }
  TempDir dir_;
  std::unique_ptr<ReplayProcess> lab_;
  int port_ = 0;
};

TEST_F(LabDashboardTest, TheLabsHomeIsTheGridPage) {
  start_seats(2);
  const auto page = http_request(port_, "GET", "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(page.body, lab_source_file("server/http/web/lab.html"));
  const auto js = http_request(port_, "GET", "/lab.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(js.body, lab_source_file("server/http/web/lab.js"));
  EXPECT_EQ(http_request(port_, "GET", "/lab.html").body, page.body);
  EXPECT_EQ(http_request(port_, "GET", "/style.css").body, lab_source_file("server/http/web/style.css"));
}

TEST_F(LabDashboardTest, InfoListsEverySeatWithItsOwnDashboard) {
  start_seats(3);
  const auto info = nlohmann::json::parse(http_request(port_, "GET", "/info").body);
  EXPECT_TRUE(info.at("lab").get<bool>());
  ASSERT_EQ(info.at("seats").size(), 3u) << info.dump();
  std::set<int> ports{port_};
  for (int i = 0; i < 3; ++i) {
    const auto& seat = info.at("seats").at(i);
    const std::string name = "s0" + std::to_string(i + 1);
    EXPECT_EQ(seat.at("seat"), name);
    EXPECT_EQ(seat.at("plant"), "aeroshield");
    EXPECT_EQ(seat.at("drawing").at("kind"), "aeroshield");
    EXPECT_NE(seat.at("where").get<std::string>().find(name + ".tty"), std::string::npos) << seat.dump();
    const int port = dashboard_url_port(seat.value("dashboard", ""));
    ASSERT_NE(port, 0) << seat.dump();
    EXPECT_TRUE(ports.insert(port).second) << "two dashboards on port " << port;
    // The seat line names the same dashboard; its "/" is the single-device page of that seat.
    EXPECT_NE(lab_->before_ready().at(i).find("seat " + name + " "), std::string::npos);
    EXPECT_NE(lab_->before_ready().at(i).find(" http 127.0.0.1:" + std::to_string(port)), std::string::npos) << lab_->before_ready().at(i);
    EXPECT_EQ(http_request(port, "GET", "/").body, lab_source_file("server/http/web/index.html"));
    const auto own = nlohmann::json::parse(http_request(port, "GET", "/info").body);
    EXPECT_EQ(own.at("mode"), "serve");
    EXPECT_EQ(own.at("plant"), "aeroshield");
  }
}

TEST_F(LabDashboardTest, FramesCarryEverySeatAndTheDrivenSeatsCommand) {
  start_seats(3);
  WebSocketClient ws(port_);
  const auto info = ws.next_of("info");
  ASSERT_TRUE(info);
  EXPECT_EQ(info->at("seats").size(), 3u);
  auto frame = ws.next_of("frame");
  ASSERT_TRUE(frame);
  ASSERT_EQ(frame->at("seats").size(), 3u) << frame->dump();
  for (const auto& s : frame->at("seats")) {
    EXPECT_FALSE(s.at("connected").get<bool>()) << s.dump();
    EXPECT_TRUE(s.at("angle_rad").is_number()) << s.dump();
    EXPECT_FALSE(s.contains("arm_rad"));
    for (const char* key : {"packets_sent", "commands", "resets", "framing_suspect"}) EXPECT_TRUE(s.at("counters").contains(key)) << key;
  }

  // A host on s02: its seat turns connected and shows its command; the others stay as they were.
  SerialHost host((dir_ / "s02.tty").string(), 250000);
  open_and_boot(host);
  for (int i = 0; i < 5; ++i) {
    host.write_float(42.5f);
    ASSERT_EQ(host.read(24).size(), 24u);
  }
  nlohmann::json s02;
  for (int i = 0; i < 50; ++i) {  // frames at the lab's 10 Hz: up to 5 s
    frame = ws.next_of("frame");
    ASSERT_TRUE(frame);
    s02 = frame_seat(*frame, "s02");
    if (s02.at("connected").get<bool>() && s02.value("command", 0.0) == 42.5) break;
  }
  EXPECT_TRUE(s02.at("connected").get<bool>()) << s02.dump();
  EXPECT_EQ(s02.value("command", 0.0), 42.5) << s02.dump();
  EXPECT_EQ(s02.value("command_name", ""), "control");
  EXPECT_GE(s02.at("counters").at("commands").get<int>(), 5);
  EXPECT_FALSE(frame_seat(*frame, "s01").at("connected").get<bool>());
  EXPECT_FALSE(frame_seat(*frame, "s03").contains("command")) << "a seat no host has commanded has no command";
  EXPECT_EQ(lab_->stop(), 0);
}

TEST_F(LabDashboardTest, AMixedLabDrawsAFurutasArmAndASeatsOwnHttpAddressIsKept) {
  const int own = free_local_port();
  const std::string lab = R"({"defaults": {"boot_ms": 100}, "seats": [
      {"name": "a1", "link": ")" + (dir_ / "a1.tty").string() + R"("},
      {"name": "f1", "plant": "furuta-seed000", "link": ")" + (dir_ / "f1.tty").string() + R"(", "http": "127.0.0.1:)" + std::to_string(own) + R"("}]})";
  start({dir_.write("lab.json", lab).string()});
  const auto info = nlohmann::json::parse(http_request(port_, "GET", "/info").body);
  ASSERT_EQ(info.at("seats").size(), 2u);
  EXPECT_EQ(info.at("seats").at(1).at("drawing").at("kind"), "furuta");
  EXPECT_EQ(info.at("seats").at(1).at("drawing").at("arm"), "theta_rad");
  EXPECT_EQ(dashboard_url_port(info.at("seats").at(1).value("dashboard", "")), own) << info.dump();
  EXPECT_NE(dashboard_url_port(info.at("seats").at(0).value("dashboard", "")), 0) << info.dump();
  WebSocketClient ws(port_);
  const auto frame = ws.next_of("frame");
  ASSERT_TRUE(frame);
  const auto f1 = frame_seat(*frame, "f1");
  EXPECT_TRUE(f1.at("angle_rad").is_number()) << f1.dump();
  EXPECT_TRUE(f1.at("arm_rad").is_number()) << f1.dump();
  EXPECT_FALSE(frame_seat(*frame, "a1").contains("arm_rad"));
}

TEST(LabDashboard, ALabWithoutHttpGivesItsSeatsNoDashboard) {
  TempDir dir;
  ReplayProcess lab({"--seats", "2", "--boot-ms", "100", "--link-dir", dir.path().string(), "--no-realtime"}, 20.0, "lab", "ready lab ");
  ASSERT_EQ(lab.before_ready().size(), 2u);
  for (const auto& line : lab.before_ready()) EXPECT_EQ(line.find(" http "), std::string::npos) << line;
  EXPECT_EQ(lab.ready_line().find(" http "), std::string::npos);
}

}  // namespace
}  // namespace hilbench::test
