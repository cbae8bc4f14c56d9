// Each balancing plant over a real pty, in real time: a real `hilbench serve` process, a C++ host that
// sees only the bytes (telemetry decoded by field name, as a lab script does) and closes the loop at
// 100 Hz for 10 s with absolute deadlines, and a second connection on the control channel that places
// the rig and watches its TRUE state. The assertions are on the physics (the true angle never leaves a
// generous band), on the loop having run (packets, bit-exact echoes) and on nothing being dropped; none
// is on timing, so a slow machine (ASan, -j2) only makes the numbers printed worse.
//
// Furutas (issue 6): the LQR of the plant's own linearisation (`hilbench lqr`), applied as volts from
// the encoder counts, catching the pendulum placed at alpha0 from upright after the counters were
// zeroed hanging. Balboa: the report's controller structure on the IMU and encoders with the report's
// 5-pole design gains (see BalboaPtyBalance below for why these and in which sign).
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "device/device_spec.hpp"
#include "periodic_timer.hpp"
#include "plant/plant_definition.hpp"
#include "protocol/packet_layout.hpp"
#include "serve/balboa_rocky_host.hpp"
#include "serve/furuta_lqr_host.hpp"
#include "serve/true_state_monitor.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr double kPeriodS = 0.01;       // the host's control period (100 Hz, as in both reports)
constexpr double kRunS = 10.0;          // how long the loop must keep it up
constexpr double kMonitorS = 0.02;      // true-state samples through the control channel
constexpr double kUprightBand = 0.3;    // rad: |true pendulum angle| at every sample
constexpr int kMinPackets = 900;        // of the nominal 1000 in 10 s: the loop really ran
constexpr double kRateFilterS = 0.002;  // the Furuta host's velocity filter: little lag (see the loop)

std::vector<std::string> serve_args(const std::string& preset, const TempDir& dir) {
  return {"--plant", preset, "--link", (dir / "dev").string(), "--boot-ms", "100", "--control", "127.0.0.1:0"};
}

void set_state(ControlClient& control, const nlohmann::json& state) {
  const auto reply = control.request_json({{"cmd", "set"}, {"state", state}});
  ASSERT_EQ(reply.value("ok", false), true) << "set " << state.dump() << ": " << reply.dump();
}

nlohmann::json true_states(ControlClient& control) { return control.request(R"({"cmd":"state"})").at("plant").at("states"); }

// Whatever the session counts as lost or mangled on the wire must not have grown since `baseline` (the
// counters once the host had its boot packet: the power-on boot before any host opened the port
// already had its banner refused).
bool is_loss_counter(const std::string& key) {
  for (const char* word : {"drop", "refused", "framing", "overflow", "lost", "discarded", "garbled", "corrupted"}) {
    if (key.find(word) != std::string::npos) return true;
  }
  return false;
}

void expect_nothing_dropped(const nlohmann::json& stats, const nlohmann::json& baseline) {
  ASSERT_TRUE(stats.is_object()) << "no stopped {...} line";
  int checked = 0;
  for (const auto& [key, value] : stats.items()) {
    if (!is_loss_counter(key) || !value.is_number()) continue;
    const double before = baseline.contains(key) && baseline[key].is_number() ? baseline[key].get<double>() : 0.0;
    EXPECT_EQ(value.get<double>() - before, 0.0) << key << " grew during the run: " << stats.dump();
    ++checked;
  }
  EXPECT_GE(checked, 5) << "the loss counters were renamed? " << stats.dump();
}

nlohmann::json counters(ControlClient& control) { return control.request(R"({"cmd":"state"})").at("counters"); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A lab's control loop runs at real-time priority when the system grants it, so that a busy machine
// (CI at -j2, a compiler on the other core) delays its wake-ups by microseconds, not scheduler slices.
// The loop only sleeps and blocks on the pty, so it never starves anything. Restored on scope exit.
class RealtimeLoopPriority {
 public:
  RealtimeLoopPriority() {
    pthread_getschedparam(pthread_self(), &policy_, &param_);
    sched_param fifo{};
    fifo.sched_priority = 10;  // below the server's release thread (20)
    granted_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &fifo) == 0;
  }
  ~RealtimeLoopPriority() {
    if (granted_) pthread_setschedparam(pthread_self(), policy_, &param_);
  }
  RealtimeLoopPriority(const RealtimeLoopPriority&) = delete;
  RealtimeLoopPriority& operator=(const RealtimeLoopPriority&) = delete;
  [[nodiscard]] bool granted() const { return granted_; }

 private:
  int policy_ = SCHED_OTHER;
  sched_param param_{};
  bool granted_ = false;
};

// The longest time between two commands: what a starved machine did to the loop (printed, not asserted).
struct LoopGaps {
  void tick() {
    const auto now = std::chrono::steady_clock::now();
    if (started) max_s = std::max(max_s, std::chrono::duration<double>(now - last).count());
    last = now;
    started = true;
  }
  std::chrono::steady_clock::time_point last;
  bool started = false;
  double max_s = 0.0;
};

// ---------------------------------------------------------------------------------------------------
// Rotary (Furuta) pendulums.

struct FurutaCase {
  std::string preset;
  std::vector<double> Q;
  double R = 1.0;
  std::vector<std::string> lqr_args;  // extra `hilbench lqr` options
  double alpha0_rad = 0.1;            // placed this far from upright after boot
  std::string pendulum_state = "alpha_rad";
};

std::string case_name(const ::testing::TestParamInfo<FurutaCase>& info) {
  std::string name = info.param.preset;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

class FurutaPtyBalance : public ::testing::TestWithParam<FurutaCase> {};

TEST_P(FurutaPtyBalance, LqrOnTheEncoderCountsKeepsItUprightForTenSecondsInRealTime) {
  const FurutaCase& c = GetParam();
  const LqrGains gains = lqr_from_cli(c.preset, c.Q, c.R, c.lqr_args);
  // Hanging at rest while the MCU boots (the counters zero there), so upright is half a turn of counts.
  nlohmann::json boot_pose;
  for (const auto& s : gains.states) boot_pose[s] = s == c.pendulum_state ? std::numbers::pi : 0.0;
  FurutaLqrHost host(c.preset, gains, {{c.pendulum_state, std::numbers::pi}}, c.pendulum_state, kRateFilterS);

  TempDir dir;
  ServeProcess server(serve_args(c.preset, dir));
  ControlClient control(control_port(server.ready_line()));
  set_state(control, boot_pose);
  SerialHost serial(server.link(), host.baud());
  ASSERT_EQ(serial.read_line(10.0), host.banner());
  ASSERT_EQ(serial.read(host.telemetry_size(), 10.0).size(), host.telemetry_size()) << "boot packet";
  const auto baseline = counters(control);

  // Placed near upright (the counters keep their hanging zero), then one 0 V exchange primes the host.
  set_state(control, {{c.pendulum_state, c.alpha0_rad}});
  serial.write(std::vector<std::uint8_t>(4, 0));
  const auto first = serial.read(host.telemetry_size(), 5.0);
  ASSERT_EQ(first.size(), host.telemetry_size());
  host.measure(first);
  const std::size_t pendulum = static_cast<std::size_t>(
      std::find(gains.states.begin(), gains.states.end(), c.pendulum_state) - gains.states.begin());
  ASSERT_LT(pendulum, gains.states.size());
  EXPECT_NEAR(host.state()[pendulum], c.alpha0_rad, 0.01) << "the host's angle from the counts";

  TrueStateMonitor monitor(control_port(server.ready_line()), c.pendulum_state, kMonitorS);
  const RealtimeLoopPriority priority;
  client::PeriodicTimer timer(kPeriodS);
  const auto t0 = std::chrono::steady_clock::now();
  int updates = 0, packets = 0, echo_mismatches = 0;
  std::int64_t skipped_ticks = 0;
  double max_command = 0.0, max_host_alpha = 0.0;
  LoopGaps gaps;
  std::vector<std::uint8_t> held(4, 0);
  while (seconds_since(t0) < kRunS) {
    skipped_ticks += timer.wait();
    gaps.tick();
    // Sample, then actuate: the only way to read this device is a command, so the host re-sends the
    // command it holds (the actuator does not change) and acts on that fresh packet at once. Acting on
    // the previous period's reply instead puts a whole sample of delay in the loop, and with it the
    // report's gains are unstable at 100 Hz (the fast closed-loop mode, −86 /s, gets |z| = 1.15): the
    // pendulum then stays up only inside a ±3 V saturation limit cycle, which a loaded machine breaks.
    for (const bool sample : {true, false}) {
      const std::vector<std::uint8_t> command = sample ? held : host.command_bytes();
      serial.write(command);
      const auto packet = serial.read(host.telemetry_size(), 2.0);
      ASSERT_EQ(packet.size(), host.telemetry_size()) << "no reply to packet " << packets << " after " << seconds_since(t0) << " s";
      ++packets;
      if (sample) host.measure(packet);
      const auto echo = std::span(packet).subspan(host.echo_offset(), command.size());
      if (!std::equal(echo.begin(), echo.end(), command.begin(), command.end())) ++echo_mismatches;
      held = command;
    }
    ++updates;
    max_command = std::max(max_command, std::abs(static_cast<double>(host.last_command())));
    max_host_alpha = std::max(max_host_alpha, std::abs(host.state()[pendulum]));
  }
  const double run_s = seconds_since(t0);
  monitor.stop();
  const auto final_state = true_states(control);
  const auto& m = monitor.summary();

  std::cout << "[balance] " << c.preset << ": K = " << nlohmann::json(gains.K).dump() << "; " << updates << " updates, " << packets << " packets in "
            << run_s << " s (" << skipped_ticks << " ticks skipped, longest gap " << gaps.max_s * 1e3 << " ms, real-time priority " << (priority.granted() ? "yes" : "no") << "); true |" << c.pendulum_state << "| max " << m.max_abs
            << " rad at " << m.max_abs_at_s << " s over " << m.samples << " samples, final " << m.last
            << "; host's max " << max_host_alpha << "; final true state " << final_state.dump() << "; max |u| "
            << max_command << "\n";
  ASSERT_TRUE(m.error.empty()) << m.error;
  EXPECT_GE(m.samples, 100) << "the true state must really have been watched";
  EXPECT_LT(m.max_abs, kUprightBand) << "the pendulum left the upright band (at " << m.max_abs_at_s << " s)";
  EXPECT_LT(std::abs(final_state.at(c.pendulum_state).get<double>()), 0.5 * kUprightBand) << "not upright at the end";
  EXPECT_GE(updates, kMinPackets) << "control updates (two packets each)";
  EXPECT_EQ(echo_mismatches, 0) << "every command must be echoed bit for bit";
  EXPECT_EQ(server.stop(), 0) << server.errors();
  const auto stats = server.final_stats();
  expect_nothing_dropped(stats, baseline);
  EXPECT_GE(stats.value("commands", 0.0), packets + 1.0) << "the priming exchange and every loop command";
}

// The report's design: Q = diag(10, 40, 120, 60), R = 6 on the motor torque (K = −1.2910, −2.9161,
// −66.3961, −8.4496), applied as the command voltage at 100 Hz. More presets: one line each.
INSTANTIATE_TEST_SUITE_P(Presets, FurutaPtyBalance,
                         ::testing::Values(FurutaCase{"furuta-seed000", {10, 40, 120, 60}, 6, {"--input", "arm_torque_nm"}},
                                           // seed 001: the report's Table 3 weights, designed on the volts the host sends
                                           FurutaCase{"furuta-seed001", {0.01, 0.1, 1000, 100}, 100, {}},
                                           FurutaCase{"furuta-seed001-simulink", {0.01, 0.1, 1000, 100}, 100, {}},
                                           // seed 004: "table" (report-numeric cannot catch 0.1 rad on 12 V; see its test)
                                           FurutaCase{"furuta-seed004-table", {10, 0, 100, 0}, 1, {}}),
                         case_name);

// ---------------------------------------------------------------------------------------------------
// Balboa (seed 002).
//
// Gains: the report's 5-pole placement in the sign of its own design (RockyGains::five_pole_design(),
// where the reasons are); the sketch's tuned gains fall (balboa_serve_test.cpp).
TEST(BalboaPtyBalance, ReportsFivePoleDesignOnTheImuAndEncodersKeepsItUpForTenSecondsInRealTime) {
  const std::string preset = "balboa-seed002";
  const ProtocolSpec protocol = load_device_spec(preset).protocol;
  BalboaPacketHost host(protocol.telemetry, protocol.command, controllers::RockyGains::five_pole_design());
  const controllers::BalboaRockyHost& rocky = host.rocky;
  TempDir dir;
  ServeProcess server(serve_args(preset, dir));
  ControlClient control(control_port(server.ready_line()));
  // Held exactly upright and still while the host calibrates its gyro and the sketch's dwell arms it.
  set_state(control, {{"tilt_rad", 0.0}, {"tilt_rate_rad_s", 0.0}});
  SerialHost serial(server.link(), protocol.baud);
  ASSERT_EQ(serial.read_line(10.0), protocol.banner);
  const std::size_t size = protocol.telemetry.size();
  std::vector<std::uint8_t> packet = serial.read(size, 10.0);
  ASSERT_EQ(packet.size(), size) << "boot packet";
  const auto baseline = counters(control);
  // The command's 4 bytes come back as cmd_left, cmd_right.
  const std::size_t echo_at = protocol.telemetry.field(protocol.telemetry.index_of("cmd_left")).offset;

  // Released with a push: 0.5 rad/s of tilt rate (the unstable mode's share of a 0.11 rad tilt at rest).
  // A rate, not a tilt: a tilt placed by teleport is invisible to the gyro the angle is integrated from.
  constexpr double kReleaseRate = 0.5;
  std::unique_ptr<TrueStateMonitor> monitor;
  const RealtimeLoopPriority priority;
  client::PeriodicTimer timer(kPeriodS);
  std::chrono::steady_clock::time_point released;
  int cycles = 0, packets = 0, echo_mismatches = 0;
  std::int64_t skipped_ticks = 0;
  int max_command = 0;
  LoopGaps gaps;
  while (!monitor || seconds_since(released) < kRunS) {
    ASSERT_LT(cycles, 400 + 3 * static_cast<int>(kRunS / kPeriodS)) << "never armed: arms " << rocky.arms();
    skipped_ticks += timer.wait();
    if (monitor) gaps.tick();
    const auto command = host.step(packet);
    const std::vector<std::uint8_t> sent(command.begin(), command.end());
    serial.write(sent);
    packet = serial.read(size, 2.0);
    ASSERT_EQ(packet.size(), size) << "no reply to command " << cycles;
    ++cycles;
    if (!std::equal(sent.begin(), sent.end(), packet.begin() + static_cast<long>(echo_at))) ++echo_mismatches;
    if (monitor) {
      ++packets;
      max_command = std::max({max_command, std::abs(int{rocky.command().first}), std::abs(int{rocky.command().second})});
    }
    if (!monitor && rocky.arms() > 0) {
      set_state(control, {{"tilt_rate_rad_s", kReleaseRate}});
      monitor = std::make_unique<TrueStateMonitor>(control_port(server.ready_line()), "tilt_rad", kMonitorS);
      released = std::chrono::steady_clock::now();
    }
  }
  const double run_s = seconds_since(released);
  monitor->stop();
  const auto final_state = true_states(control);
  const auto& m = monitor->summary();
  std::cout << "[balance] " << preset << ": armed after " << cycles - packets << " cycles; " << packets << " packets in "
            << run_s << " s (" << skipped_ticks << " ticks skipped, longest gap " << gaps.max_s * 1e3 << " ms, real-time priority " << (priority.granted() ? "yes" : "no") << "); true |tilt| max " << m.max_abs << " rad at "
            << m.max_abs_at_s << " s over " << m.samples << " samples, final " << m.last << "; trips " << rocky.trips()
            << "; max |command| " << max_command << "; final true state " << final_state.dump() << "\n";
  ASSERT_TRUE(m.error.empty()) << m.error;
  EXPECT_EQ(rocky.arms(), 1);
  EXPECT_EQ(rocky.trips(), 0) << "the sketch's 0.78 rad shutoff cut the motors";
  EXPECT_GE(m.samples, 100);
  EXPECT_LT(m.max_abs, kUprightBand);
  EXPECT_LT(std::abs(final_state.at("tilt_rad").get<double>()), 0.5 * kUprightBand);
  EXPECT_GE(packets, kMinPackets);
  EXPECT_EQ(echo_mismatches, 0);
  EXPECT_EQ(server.stop(), 0) << server.errors();
  expect_nothing_dropped(server.final_stats(), baseline);
}

}  // namespace
}  // namespace hilbench::test
