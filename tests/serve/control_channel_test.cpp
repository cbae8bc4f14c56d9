// The JSON control channel of a running server: each request changes the device the way it says, and
// each bad request gets its specific error while the serial host keeps being served.
#include <cmath>
#include <thread>

#include "serve_fixture.hpp"
#include "support/control_client.hpp"
#include "support/run_process.hpp"

namespace hilbench::test {
namespace {

class ControlTest : public ServeTest {
 protected:
  void SetUp() override {
    start({"--control", "127.0.0.1:0"});
    control_ = std::make_unique<ControlClient>(control_port(server_->ready_line()));
    host_ = open_host();
    open_and_boot(*host_);
  }
  double true_state(const char* name) { return control_->request(R"({"cmd":"state"})")["plant"]["states"][name].get<double>(); }
  std::unique_ptr<ControlClient> control_;
  std::unique_ptr<SerialHost> host_;
};

TEST_F(ControlTest, StateReportsPlantMcuAndCounters) {
  exchange(*host_, 25.0f);
  const auto s = control_->request(R"({"cmd":"state"})");
  EXPECT_TRUE(s["ok"].get<bool>());
  EXPECT_TRUE(s["plant"]["states"].contains("theta_rad"));
  EXPECT_TRUE(s["mcu"]["booted"].get<bool>());
  EXPECT_EQ(s["mcu"]["last_command_hex"], "0000c841");
  EXPECT_EQ(s["mcu"]["firmware"]["pwm"], 63);
  EXPECT_EQ(s["counters"]["commands"], 1);
  EXPECT_TRUE(s["mcu"]["last_telemetry"].contains("output"));
}

TEST_F(ControlTest, PotentiometerReachesTheHostTenBitQuantised) {
  EXPECT_TRUE(control_->request(R"({"cmd":"set","pot":30})")["ok"].get<bool>());
  const AeroPacket p = exchange(*host_, 0.0f);
  EXPECT_FLOAT_EQ(p.potentiometer, 307.0f * 100.0f / 1024.0f);  // floor(0.30 * 1024) counts
}

TEST_F(ControlTest, TapChangesTheTrueVelocity) {
  const auto r = control_->request(R"({"cmd":"tap","dtheta":3.0})");
  ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
  EXPECT_NEAR(r["velocity_after"].get<double>() - r["velocity_before"].get<double>(), 3.0, 1e-9);
  // An impulse of 1.1e-4 N m s on J = 1.1e-4 kg m^2 is 1 rad/s.
  const auto i = control_->request(R"({"cmd":"tap","impulse":1.1e-4})");
  EXPECT_NEAR(i["velocity_after"].get<double>() - i["velocity_before"].get<double>(), 1.0, 1e-9);
  // The host sees the pendulum swing.
  float max_output = 0;
  for (int k = 0; k < 50; ++k) max_output = std::max(max_output, exchange(*host_, 0.0f).output);
  EXPECT_GT(max_output, 1.0f);
}

TEST_F(ControlTest, HeldTorqueTurnsThePendulumThenStops) {
  const double before = true_state("theta_rad");
  EXPECT_TRUE(control_->request(R"({"cmd":"torque","value":0.005,"for_s":0.3})")["ok"].get<bool>());
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const auto during = control_->request(R"({"cmd":"state"})");
  EXPECT_EQ(during["plant"]["disturbances"]["torque_nm"], 0.005);
  EXPECT_GT(during["plant"]["states"]["theta_rad"].get<double>(), before + 0.05);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(control_->request(R"({"cmd":"state"})")["plant"]["disturbances"]["torque_nm"], 0.0);
}

TEST_F(ControlTest, SetStatePlacesThePendulumAndTheSensorSeesIt) {
  const auto r = control_->request(R"({"cmd":"set","state":{"theta_rad":0.5,"omega_rad_s":0}})");
  ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
  // Placed at 0.5 rad (28.6°) and let go: the very next packet reads about that angle, then it swings back.
  EXPECT_NEAR(exchange(*host_, 0.0f).output, 28.6f, 1.5f);
  EXPECT_EQ(control_->request(R"({"cmd":"set","state":{"phi":1}})")["error"],
            "set.state.phi: unknown state (known: theta_rad, omega_rad_s, motor_v)");
  EXPECT_EQ(control_->request(R"({"cmd":"set","state":{"theta_rad":"x"}})")["error"], "set.state.theta_rad: expected a finite number");
  EXPECT_EQ(control_->request(R"({"cmd":"set","state":[1]})")["error"], "set.state: expected an object of state names to values");
}

TEST_F(ControlTest, LiveParameterChangeIsValidatedAndApplied) {
  EXPECT_TRUE(control_->request(R"({"cmd":"set","params":{"thrust_a":0}})")["ok"].get<bool>());
  for (int k = 0; k < 200; ++k) exchange(*host_, 100.0f);  // full thrust, but the propeller is dead
  EXPECT_NEAR(true_state("theta_rad"), 0.0, 1e-3);
  const auto bad = control_->request(R"({"cmd":"set","params":{"thrust_a":23,"gravity_b":-1}})");
  EXPECT_FALSE(bad["ok"].get<bool>());
  EXPECT_NE(bad["error"].get<std::string>().find("set.params.gravity_b"), std::string::npos);
  // Nothing of a rejected request is applied.
  EXPECT_EQ(control_->request(R"({"cmd":"state"})")["plant"]["params"]["thrust_a"], 0.0);
}

TEST_F(ControlTest, HoldKeepsTheAngleUntilReleased) {
  const auto r = control_->request(R"({"cmd":"hold","theta":0.5})");
  ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
  // A hand at 0.5 rad (28.6°) against full thrust: the host reads the held angle, steady.
  for (int k = 0; k < 100; ++k) {
    const AeroPacket p = exchange(*host_, 100.0f);
    ASSERT_NEAR(p.output, 0.5 * 180 / 3.14159265358979, 0.07);
  }
  EXPECT_TRUE(control_->request(R"({"cmd":"state"})")["plant"]["held"].get<bool>());
  EXPECT_TRUE(control_->request(R"({"cmd":"release"})")["was_held"].get<bool>());
  float last = 0;
  for (int k = 0; k < 100; ++k) last = exchange(*host_, 100.0f).output;
  EXPECT_GT(last, 40.0f) << "released under full thrust, it rises";
}

TEST_F(ControlTest, ResetRebootsLikeReopeningThePort) {
  EXPECT_TRUE(control_->request(R"({"cmd":"reset"})")["ok"].get<bool>());
  open_and_boot(*host_);
  EXPECT_EQ(exchange(*host_, 5.0f).control, 5.0f);
}

TEST_F(ControlTest, BadRequestsGetTheirSpecificErrorAndServingGoesOn) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"not json", "malformed JSON at byte"},
      // Bytes that are not UTF-8, quoted in the parse error: the reply used to throw while being written,
      // which ended the server (found by tests/fuzz/fuzz_control).
      {"{\"cmd\":\xe1\xdd\"x\"}", "malformed JSON at byte"},
      // A number beyond a double's range: nlohmann's out_of_range escaped the dispatcher and ended the server.
      {R"({"cmd":"tap","dtheta":1e999})", "malformed JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'"},
      {"[1,2]", "expected a JSON object per line"},
      {R"({"cmd":"fly"})", "unknown cmd 'fly'"},
      {R"({"nocmd":1})", "missing key 'cmd'"},
      {R"({"cmd":7})", "cmd: expected a string, got a number"},
      {R"({"cmd":"set","pot":"high"})", "set.pot: expected a number, got a string"},
      {R"({"cmd":"set","pot":150})", "set.pot: 150 is out of range [0, 100]"},
      {R"({"cmd":"set","volume":3})", "set.volume: unknown key"},
      {R"({"cmd":"tap"})", "tap: give exactly one of dtheta"},
      {R"({"cmd":"torque","value":1e9})", "torque.value: 1e+09 is out of range [-100, 100]"},
      {std::string(70000, 'x'), "line over 65536 bytes"},
  };
  for (const auto& [line, message] : cases) {
    const auto r = control_->request(line);
    EXPECT_FALSE(r["ok"].get<bool>()) << line.substr(0, 40);
    EXPECT_NE(r["error"].get<std::string>().find(message), std::string::npos) << r.dump();
  }
  EXPECT_EQ(exchange(*host_, 9.0f).control, 9.0f) << "the serial host is still served";
  EXPECT_TRUE(control_->request(R"({"cmd":"state"})")["ok"].get<bool>()) << "and the control channel too";
}

TEST(ControlToken, WrongOrMissingTokenIsRefusedAndCounted) {
  TempDir dir;
  ServeProcess server({"--link", (dir / "t.tty").string(), "--boot-ms", "50", "--no-realtime", "--control", "127.0.0.1:0",
                       "--control-token", "s3cret"});
  ControlClient control(control_port(server.ready_line()));
  EXPECT_EQ(control.request(R"({"cmd":"state"})")["error"], "refused: missing token");
  EXPECT_EQ(control.request(R"({"cmd":"state","token":"guess"})")["error"], "refused: wrong token");
  EXPECT_TRUE(control.request(R"({"cmd":"state","token":"s3cret"})")["ok"].get<bool>());
  server.stop();
  EXPECT_EQ(server.final_stats()["control_refused"], 2);
}

TEST(ControlToken, NonLoopbackBindWithoutTokenIsRefusedAtStart) {
  const ProcessResult r = run_hilbench({"serve", "--control", "0.0.0.0:0", "--link", "/tmp/hilbench-never.tty"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("binding to a non-loopback address needs --control-token"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hilbench::test
