// The web dashboard's server side, against a real `hilbench serve --http` process: the embedded page,
// clear HTTP errors, the WebSocket state stream, actions through the control channel's dispatcher,
// the token, and bad messages that get an error while the server keeps serving.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "serve/serve_fixture.hpp"
#include "support/control_client.hpp"
#include "support/run_process.hpp"
#include "web_client.hpp"

namespace hilbench::test {
namespace {

std::string source_file(const std::string& relative) {
  std::ifstream in(source_dir() + "/" + relative, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class DashboardTest : public ServeTest {
 protected:
  void start_dashboard(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--http", "127.0.0.1:0", "--control", "127.0.0.1:0"};
    args.insert(args.end(), extra.begin(), extra.end());
    start(args);
    port_ = http_port(server_->ready_line());
  }
  int port_ = 0;
};

TEST_F(DashboardTest, ServesTheEmbeddedPageByteForByte) {
  start_dashboard();
  const auto page = http_request(port_, "GET", "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(page.body, source_file("server/http/web/index.html"));
  const auto js = http_request(port_, "GET", "/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(js.body, source_file("server/http/web/app.js"));
  EXPECT_EQ(http_request(port_, "GET", "/style.css").body, source_file("server/http/web/style.css"));
  const auto info = nlohmann::json::parse(http_request(port_, "GET", "/info?x=1").body);
  EXPECT_EQ(info["mode"], "serve");
  EXPECT_EQ(info["plant"], "aeroshield");
  EXPECT_FALSE(info["token_required"].get<bool>());
  // The page draws what the device file says, not a guess from signal names.
  EXPECT_EQ(info["device"]["name"], "aeroshield");
  EXPECT_EQ(info["device"]["drawing"]["kind"], "aeroshield");
  EXPECT_EQ(info["device"]["drawing"]["angle"], "theta_rad");
}

TEST_F(DashboardTest, AFurutaSaysItIsDrawnAsOneWithItsPendulumAndArmAngles) {
  start_dashboard({"--plant", "furuta-seed004"});
  const auto info = nlohmann::json::parse(http_request(port_, "GET", "/info").body);
  EXPECT_EQ(info["device"]["name"], "furuta");
  EXPECT_EQ(info["device"]["firmware"], "encoder_motor");
  EXPECT_EQ(info["device"]["drawing"]["kind"], "furuta");
  EXPECT_EQ(info["device"]["drawing"]["angle"], "alpha_rad");
  EXPECT_EQ(info["device"]["drawing"]["arm"], "theta_rad");
}

TEST_F(DashboardTest, UnknownPathsAndMethodsGetClearErrors) {
  start_dashboard();
  const auto missing = http_request(port_, "GET", "/nope.js");
  EXPECT_EQ(missing.status, 404);
  EXPECT_NE(missing.body.find("not found: /nope.js"), std::string::npos) << missing.body;
  const auto post = http_request(port_, "POST", "/");
  EXPECT_EQ(post.status, 405);
  EXPECT_NE(post.body.find("only answers GET"), std::string::npos) << post.body;
  EXPECT_EQ(http_request(port_, "GET", "/").status, 200);  // still serving
}

TEST_F(DashboardTest, StreamsFramesAtTheConfiguredRate) {
  start_dashboard({"--http-rate", "50"});
  WebSocketClient ws(port_);
  const auto info = ws.next_of("info");
  ASSERT_TRUE(info);
  EXPECT_EQ((*info)["rate_hz"], 50.0);
  EXPECT_TRUE((*info)["controls"].get<bool>());
  const auto first = ws.next_of("frame");
  ASSERT_TRUE(first);
  EXPECT_TRUE((*first)["states"].contains("theta_rad"));
  EXPECT_TRUE((*first)["counters"].contains("nonfinite_commands"));
  const auto t0 = std::chrono::steady_clock::now();
  int frames = 0;
  std::uint64_t last_seq = (*first)["seq"].get<std::uint64_t>();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2)) {
    const auto f = ws.next_of("frame");
    ASSERT_TRUE(f);
    EXPECT_GT((*f)["seq"].get<std::uint64_t>(), last_seq);
    last_seq = (*f)["seq"].get<std::uint64_t>();
    ++frames;
  }
  // 100 expected; generous bounds for a loaded machine and sanitizers.
  EXPECT_GT(frames, 40);
  EXPECT_LT(frames, 130);
}

TEST_F(DashboardTest, ActionsGoThroughTheControlChannelsHandler) {
  start_dashboard();
  ControlClient control(control_port(server_->ready_line()));
  WebSocketClient ws(port_);
  ASSERT_TRUE(ws.next_of("info"));
  const auto set = ws.request({{"cmd", "set"}, {"pot", 30}});
  EXPECT_TRUE(set["ok"].get<bool>()) << set.dump();
  EXPECT_EQ(control.request(R"({"cmd":"state"})")["mcu"]["firmware"]["potentiometer_percent"], 30.0);
  const auto tap = ws.request({{"cmd", "tap"}, {"dtheta", 1.5}});
  ASSERT_TRUE(tap["ok"].get<bool>()) << tap.dump();
  EXPECT_NEAR(tap["velocity_after"].get<double>() - tap["velocity_before"].get<double>(), 1.5, 1e-9);
  // Same validation, same words, as the JSON-lines channel.
  const auto bad = ws.request({{"cmd", "set"}, {"pot", 300}});
  EXPECT_FALSE(bad["ok"].get<bool>());
  EXPECT_EQ(bad["error"], control.request(R"({"cmd":"set","pot":300})")["error"]);
  const auto on = ws.request({{"cmd", "fault"}, {"name", "sensor_noise"}});
  ASSERT_TRUE(on["ok"].get<bool>()) << on.dump();
  const auto frame = ws.next_of("frame");
  ASSERT_TRUE(frame);
  EXPECT_TRUE((*frame)["faults_active"].contains("sensor_noise"));
  const auto stats = control.request(R"({"cmd":"state"})")["counters"];
  EXPECT_GE(stats["control_requests"].get<int>(), 5);  // one dispatcher counts both front ends
}

TEST_F(DashboardTest, BadWebSocketMessagesGetAnErrorAndServingGoesOn) {
  start_dashboard();
  WebSocketClient ws(port_);
  ASSERT_TRUE(ws.next_of("info"));
  ws.send_text("this is not json");
  auto e = ws.next_of("error");
  ASSERT_TRUE(e);
  EXPECT_NE((*e)["error"].get<std::string>().find("malformed JSON at byte"), std::string::npos) << e->dump();
  ws.send_text("[1,2]");
  e = ws.next_of("error");
  ASSERT_TRUE(e);
  EXPECT_NE((*e)["error"].get<std::string>().find("expected a JSON object"), std::string::npos);
  ws.send_binary(std::string("\x00\x01\x02", 3));
  e = ws.next_of("error");
  ASSERT_TRUE(e);
  EXPECT_NE((*e)["error"].get<std::string>().find("binary messages are not understood"), std::string::npos);
  // Each of these ended the server (found by tests/fuzz/fuzz_websocket): a number beyond a double's range
  // (nlohmann's out_of_range, not a parse error), a "cmd" that is not a string (read as the hello's string).
  // (Text that is not UTF-8 cannot reach the page's handler: Beast fails such a text frame with 1007, as
  // RFC 6455 asks.)
  ws.send_text(R"({"cmd":"tap","dtheta":1e999})");
  e = ws.next_of("error");
  ASSERT_TRUE(e);
  EXPECT_NE((*e)["error"].get<std::string>().find("number overflow parsing '1e999'"), std::string::npos) << e->dump();
  const auto numeric = ws.request({{"cmd", 7}});
  EXPECT_FALSE(numeric["ok"].get<bool>());
  EXPECT_NE(numeric["error"].get<std::string>().find("cmd: expected a string"), std::string::npos) << numeric.dump();
  const auto unknown = ws.request({{"cmd", "explode"}});
  EXPECT_FALSE(unknown["ok"].get<bool>());
  EXPECT_NE(unknown["error"].get<std::string>().find("unknown cmd 'explode'"), std::string::npos);
  EXPECT_TRUE(ws.next_of("frame"));  // the same connection still streams

  // A message beyond the limit closes that connection (1009, too big); others are unaffected.
  WebSocketClient big(port_);
  ASSERT_TRUE(big.next_of("info"));
  big.send_text(std::string(200 * 1024, ' '));
  while (big.next(5.0)) {
  }
  EXPECT_TRUE(big.closed());
  EXPECT_EQ(big.close_code(), 1009u);
  EXPECT_TRUE(ws.request({{"cmd", "set"}, {"pot", 40}})["ok"].get<bool>());
  WebSocketClient again(port_);
  EXPECT_TRUE(again.next_of("frame"));

  server_->stop();
  const auto stats = server_->final_stats();
  EXPECT_EQ(stats["dashboard"]["bad_messages"], 4);
  EXPECT_GE(stats["dashboard"]["pages_total"], 3);
}

TEST_F(DashboardTest, TokenIsAskedForBeforeAnythingStreams) {
  start_dashboard({"--control-token", "s3cret"});
  EXPECT_TRUE(nlohmann::json::parse(http_request(port_, "GET", "/info").body)["token_required"].get<bool>());
  WebSocketClient ws(port_);
  const auto info = ws.next_of("info");
  ASSERT_TRUE(info);
  EXPECT_TRUE((*info)["token_required"].get<bool>());
  EXPECT_FALSE(ws.next_of("frame", 0.5)) << "frames before the token";
}

TEST_F(DashboardTest, TokenRefusalsAreClearAndTheRightTokenStreams) {
  start_dashboard({"--control-token", "s3cret"});
  WebSocketClient ws(port_);
  ASSERT_TRUE(ws.next_of("info"));
  auto r = ws.request({{"cmd", "tap"}, {"dtheta", 1}});
  EXPECT_FALSE(r["ok"].get<bool>());
  EXPECT_NE(r["error"].get<std::string>().find("needs the control token"), std::string::npos) << r.dump();
  r = ws.request({{"cmd", "hello"}, {"token", "guess"}});
  EXPECT_FALSE(r["ok"].get<bool>());
  EXPECT_EQ(r["error"], "refused: wrong token");
  r = ws.request({{"cmd", "hello"}, {"token", "s3cret"}});
  EXPECT_TRUE(r["ok"].get<bool>()) << r.dump();
  EXPECT_TRUE(ws.next_of("frame"));
  // Each action still carries the token, checked by the shared dispatcher like a control request.
  r = ws.request({{"cmd", "tap"}, {"dtheta", 1}});
  EXPECT_EQ(r["error"], "refused: missing token");
  r = ws.request({{"cmd", "tap"}, {"dtheta", 1}, {"token", "s3cret"}});
  EXPECT_TRUE(r["ok"].get<bool>()) << r.dump();
}

TEST(DashboardOptions, NonLoopbackWithoutTokenAndBadRatesAreRefused) {
  TempDir dir;
  auto r = run_hilbench({"serve", "--link", (dir / "d.tty").string(), "--http", "0.0.0.0:0", "--boot-ms", "50", "--no-realtime"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--http 0.0.0.0:0: binding to a non-loopback address needs --control-token"), std::string::npos) << r.err;
  r = run_hilbench({"serve", "--link", (dir / "d.tty").string(), "--http", "127.0.0.1:0", "--http-rate", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--http-rate"), std::string::npos) << r.err;
  r = run_hilbench({"serve", "--link", (dir / "d.tty").string(), "--http", "nonsense"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--http"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hilbench::test
