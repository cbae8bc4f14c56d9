// The report's own Balboa sketch (balboa_text firmware, preset balboa-seed002-firmware) run in-process on
// the MCU engine with no wall clock: boot, arming after the 0.3 s dwell, the periodic telemetry line,
// the on-board balancing loop and its 0.78 rad shutoff. Also the text line layout as data.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/config_error.hpp"
#include "core/fixtures_path.hpp"
#include "device/device.hpp"
#include "protocol/packet_layout.hpp"
#include "protocol/text_line_layout.hpp"
#include "support/device_files.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr BenchNs kMs = kNsPerMs;

// The robot on the bench: the plant, the engine running the sketch, and what it printed with times.
struct Rocky {
  explicit Rocky(std::uint64_t seed = 1) {
    DeviceOptions o;
    o.boot_ms = 1101.0;  // nominal: settle 1000 ms + 100 calibration reads + 1
    o.seed = seed;
    device = build_device(load_device_spec("balboa-seed002-firmware"), o);
    plant = &device->plant();
    engine = &device->engine();
    protocol = &device->protocol();
  }
  // Runs to t and appends the bytes released by then.
  void run_to(BenchNs t) {
    engine->run_until(t);
    for (const auto& b : engine->take_scheduled()) {
      text += static_cast<char>(b.value);
      if (b.value == '\n') line_times.push_back(b.release);
    }
    max_tilt = std::max(max_tilt, std::abs(plant->state()[0]));
  }
  [[nodiscard]] std::vector<std::string> lines() const {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l + "\n");
    return out;
  }
  [[nodiscard]] nlohmann::json state() const { return engine->firmware().state_json(); }

  std::unique_ptr<Device> device;
  PlantSimulator* plant = nullptr;
  McuEngine* engine = nullptr;
  const ProtocolSpec* protocol = nullptr;
  std::string text;
  std::vector<BenchNs> line_times;
  double max_tilt = 0;
};

TEST(BalboaText, ArmsAfterTheDwellAndPrintsTheTabSeparatedLine) {
  Rocky r;
  r.plant->hold(0, 1, 0.03);  // a hand holds the robot near upright, as the sketch's instructions say
  r.engine->power_on(0);
  r.run_to(1100 * kMs);
  EXPECT_EQ(r.text, "") << "nothing before loop() starts";
  r.run_to(1300 * kMs);
  EXPECT_EQ(r.state()["start_flag"], false);
  r.run_to(1500 * kMs);
  EXPECT_EQ(r.state()["start_flag"], true) << "31 updates of ~11 ms inside +-0.1 rad";
  const auto lines = r.lines();
  ASSERT_GE(lines.size(), 4u);
  bool starting = false;
  for (const auto& l : lines) starting = starting || l == "Starting\r\n";
  EXPECT_TRUE(starting) << r.text;
  // Every telemetry line: five 2-decimal fields, tabs, CR LF; the angle is the held tilt, speedCont 0.00.
  TextLine parsed(*r.protocol->telemetry_line);
  parsed.parse(lines.front());
  EXPECT_EQ(lines.front(), "0.03\t0.00\t0.00\t0.00\t0.00\r\n");
  EXPECT_NEAR(parsed.get_number(0), 0.03, 1e-12);
  // The print interval is > 103 ms of millis(): 104-106 ms of real time.
  for (std::size_t i = 2; i < r.line_times.size(); ++i) {
    const double gap_ms = static_cast<double>(r.line_times[i] - r.line_times[i - 1]) / 1e6;
    if (lines[i] == "Starting\r\n" || lines[i - 1] == "Starting\r\n") continue;
    EXPECT_GT(gap_ms, 103.0);
    EXPECT_LT(gap_ms, 107.0);
  }
  // Update period: the timed block runs when millis() − prev > 10, i.e. every ~11 ms.
  const double updates = r.state()["updates"];
  EXPECT_NEAR((1500.0 - 1101.0) / updates, 11.0, 0.3);
}

// The report's final gains in the report's own model: the fast modes are stable (the robot catches the
// released tilt), but the slow mode is not (linear analysis, docs/reference/seed_002.md §3.4: a real pole at +0.295/s,
// made faster here by the ~11 ms update and saturation), so the robot drives off and the 0.78 rad shutoff
// trips after a few seconds. The report's "hardware-stable" is NOT reproduced by its model; this test
// pins down what the emulation does, so a change to the plant or the sketch shows up here.
TEST(BalboaText, TheReportsControllerCatchesTheTiltThenItsSlowModeDivergesToTheShutoff) {
  Rocky r(7);
  r.plant->hold(0, 1, 0.02);
  r.engine->power_on(0);
  r.run_to(1600 * kMs);
  ASSERT_EQ(r.state()["start_flag"], true);
  r.plant->release();  // let go after the buzzer
  BenchNs tripped_at = -1;
  double max_tilt_first_s = 0;
  for (BenchNs t = 1600 * kMs; t <= 11600 * kMs; t += 10 * kMs) {
    r.run_to(t);
    if (t <= 2600 * kMs) max_tilt_first_s = std::max(max_tilt_first_s, std::abs(r.plant->state()[0]));
    if (tripped_at < 0 && r.state()["trips"] != 0) tripped_at = t;
  }
  const double up_s = tripped_at < 0 ? 10.0 : static_cast<double>(tripped_at - 1600 * kMs) / 1e9;
  std::cout << "[balboa] report controller from 0.02 rad: up " << up_s << " s, max |tilt| in the first second "
            << max_tilt_first_s << " rad\n";
  EXPECT_LT(max_tilt_first_s, 0.05) << "the released tilt is caught";
  EXPECT_GT(up_s, 1.5);
  EXPECT_LT(up_s, 10.0) << "if this fails the report's controller now balances: update the README numbers";
  // The shutoff: motors off, disarmed, and no re-arm while the body is down.
  EXPECT_EQ(r.state()["start_flag"], false);
  EXPECT_EQ(r.state()["applied_u_left"], 0.0);
  EXPECT_EQ(r.state()["arms"], 1);
  EXPECT_EQ(r.plant->inputs()[0], 0.0);
}

TEST(BalboaTextLayout, ArduinoFloatPrintingAndLayoutErrors) {
  EXPECT_EQ(arduino_print_float(0.006, 2), "0.01");   // + 0.005 rounding, then truncation
  EXPECT_EQ(arduino_print_float(0.005, 2), "0.00");   // 0.005f + 0.005f = 0.0099999998f on the AVR
  EXPECT_EQ(arduino_print_float(-0.001, 2), "-0.00");
  EXPECT_EQ(arduino_print_float(1.0 / 3.0, 2), "0.33");
  EXPECT_EQ(arduino_print_float(12.345, 0), "12");
  EXPECT_EQ(arduino_print_float(std::nan(""), 2), "nan");
  EXPECT_EQ(arduino_print_float(5e9, 2), "ovf");
  EXPECT_EQ(arduino_print_long(-42.9), "-42");

  TempDir dir;
  nlohmann::json proto;
  std::ifstream(locate_fixture("protocol", "protocols", "balboa-text").file) >> proto;
  const auto error_of = [&](const nlohmann::json& j) {
    std::ofstream(dir / "p.json") << j.dump();
    try {
      (void)load_protocol((dir / "p.json").string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto bad = proto;
  bad["telemetry"]["fields"][2]["type"] = "double";
  EXPECT_NE(error_of(bad).find("p.json: telemetry.fields[2] (speedL): unknown type \"double\" (known: float, int)"), std::string::npos)
      << error_of(bad);
  bad = proto;
  bad["telemetry"]["fields"][0]["decimals"] = 9;
  EXPECT_NE(error_of(bad).find("telemetry.fields[0] (angle_rad).decimals: expected an integer in [0, 7]"), std::string::npos) << error_of(bad);
  bad = proto;
  bad["telemetry"]["fields"][1]["name"] = "angle_rad";
  EXPECT_NE(error_of(bad).find("telemetry.fields[1]: duplicate field name \"angle_rad\""), std::string::npos) << error_of(bad);
  bad = proto;
  bad["telemetry"]["format"] = "csv";
  EXPECT_NE(error_of(bad).find("telemetry.format: expected \"text\" (or no format for a packed struct), got \"csv\""), std::string::npos) << error_of(bad);
  bad = proto;
  bad["telemetry"].erase("terminator");
  EXPECT_NE(error_of(bad).find("telemetry.terminator: missing key"), std::string::npos) << error_of(bad);
  // The layout is data: a field the firmware has no variable for is named at load.
  bad = proto;
  bad["telemetry"]["fields"][4]["name"] = "battery_mv";
  {
    TempDir files;
    const std::string plant = edited_preset(files, "balboa-seed002-firmware", {.protocol = [&](nlohmann::json& p) { p = bad; }});
    try {
      (void)build_device(load_device_spec(plant), DeviceOptions{});
      ADD_FAILURE() << "expected an error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("protocol.json: telemetry.fields[4] (battery_mv): the balboa_text firmware has no such variable"),
                std::string::npos)
          << e.what();
    }
  }
  // Reordered, with other decimals: the line follows the file.
  auto reordered = proto;
  reordered["telemetry"]["fields"] = nlohmann::json::array(
      {{{"name", "speedCont"}, {"type", "int"}}, {{"name", "angle_rad"}, {"type", "float"}, {"decimals", 3}}});
  reordered["telemetry"]["separator"] = ",";
  std::ofstream(dir / "r.json") << reordered.dump();
  TextLine line(*load_protocol((dir / "r.json").string()).telemetry_line);
  line.set("angle_rad", -0.0314);
  line.set("speedCont", 0);
  EXPECT_EQ(line.encode(), "0,-0.031\r\n");
  line.parse("7,1.250\r\n");
  EXPECT_EQ(line.get_number(0), 7.0);
  EXPECT_THROW(line.parse("8"), std::invalid_argument);
  EXPECT_THROW(line.parse("9,abc"), std::invalid_argument);
  // A line that does not parse changes nothing: a listening host keeps the last good line's values
  // (found by tests/fuzz/fuzz_text_telemetry: the fields before the bad one were overwritten).
  EXPECT_EQ(line.get_number(0), 7.0);
  EXPECT_EQ(line.get_number(1), 1.25);
}

}  // namespace
}  // namespace hilbench::test
