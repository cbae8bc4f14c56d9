// What a device's files say is what serve does, a flag overrides the file and says so, and a flag or
// fault the chosen device does not have is refused at start, for every preset. (serve once shadowed the
// device file's I2C read time with its own --i2c-us default, and accepted --fault magnet_lost on a Furuta.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "device/device.hpp"
#include "device/device_spec.hpp"
#include "serve_fixture.hpp"
#include "support/device_files.hpp"
#include "support/run_process.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

// The AeroShield's modelled cycle from a command's last byte to its reply's last byte with no poll delay
// (device file timing: read 16, actuate 32, I2C, ADC 112, pack 15; 24 bytes at 250000 baud: 960 us).
double cycle_us(double i2c_us) { return 16 + 32 + i2c_us + 112 + 15 + 960; }

class DeviceFileTest : public ServeTest {
 protected:
  // Serves `plant` with a record, exchanges `n` commands after the boot, stops; each command's cycle in
  // model time (the record's arrival of its last byte to the reply's last byte).
  std::vector<double> cycles(const std::string& plant, std::vector<std::string> extra, int n) {
    extra.insert(extra.end(), {"--plant", plant, "--seed", "7", "--record", (dir_ / "rec.csv").string()});
    start(extra);
    auto host = open_host();
    open_and_boot(*host);
    for (int i = 0; i < n; ++i) exchange(*host, 10.0f);
    host.reset();
    server_->stop();
    const CsvTable rec = read_csv(dir_ / "rec.csv");
    const auto done = rec.numeric_column("reply_done_model_s"), arrival = rec.numeric_column("cmd_arrival_model_s");
    // Row 0 is open_and_boot's exchange, whose command may arrive while setup() still runs: the cycles
    // are those of the n commands after it.
    std::vector<double> out;
    for (std::size_t i = 1; i < done.size(); ++i) {
      if (std::isfinite(arrival[i])) out.push_back((done[i] - arrival[i]) * 1e6);
    }
    return out;
  }
  std::string settings_line() const {
    const std::string& out = server_->output();
    const auto at = out.find("settings ");
    return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
  }
};

TEST_F(DeviceFileTest, ServeTakesTheI2cReadTimeFromTheDeviceFileAndTheFlagOverridesIt) {
  TempDir files;
  const std::string plant = edited_preset(files, "aeroshield", {.device = [](nlohmann::json& d) { d["timing"]["i2c_read_us"] = 3000; }});
  for (const double c : cycles(plant, {"--loop-jitter", "fixed:0"}, 5)) EXPECT_NEAR(c, cycle_us(3000), 0.01);
  EXPECT_NE(settings_line().find("i2c_read_us=3000 (" + (files / "device.json").string() + ")"), std::string::npos) << settings_line();

  for (const double c : cycles(plant, {"--loop-jitter", "fixed:0", "--i2c-us", "1000"}, 5)) EXPECT_NEAR(c, cycle_us(1000), 0.01);
  EXPECT_NE(settings_line().find("i2c_read_us=1000 (--i2c-us)"), std::string::npos) << settings_line();
}

TEST_F(DeviceFileTest, ServeTakesTheLoopPeriodFromTheDeviceFileAndTheFlagOverridesIt) {
  TempDir files;
  // loop() polls Serial.available() once per pass: a command waits up to one pass before it is seen.
  const std::string plant = edited_preset(files, "aeroshield", {.device = [](nlohmann::json& d) { d["uart"]["loop_period_us"] = 400; }});
  const std::vector<double> slow = cycles(plant, {}, 60);
  ASSERT_GE(slow.size(), 60u);
  double longest = 0, sum = 0;
  for (const double c : slow) {
    const double wait = c - cycle_us(546.3);
    EXPECT_GE(wait, -0.01);
    EXPECT_LE(wait, 400.01);
    longest = std::max(longest, wait);
    sum += wait;
  }
  EXPECT_GT(longest, 300.0) << "with the shipped 8 us loop no wait exceeds 8 us";
  EXPECT_GT(sum / static_cast<double>(slow.size()), 100.0);
  EXPECT_NE(settings_line().find("loop_jitter=uniform:0:400 (" + (files / "device.json").string() + ")"), std::string::npos)
      << settings_line();

  for (const double c : cycles(plant, {"--loop-jitter", "fixed:0"}, 5)) EXPECT_NEAR(c, cycle_us(546.3), 0.01);
  EXPECT_NE(settings_line().find("loop_jitter=fixed:0 (--loop-jitter)"), std::string::npos) << settings_line();
}

std::vector<std::string> presets() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(source_dir()) / "fixtures" / "plants")) {
    out.push_back(entry.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A valid value for each device option, as a flag and as DeviceOptions.
std::vector<std::string> flag_with_value(DeviceOption option) {
  switch (option) {
    case DeviceOption::i2c_read_us: return {"--i2c-us", "700"};
    case DeviceOption::i2c_jitter: return {"--i2c-jitter", "fixed"};
    case DeviceOption::pwm: return {"--pwm", "avr"};
    case DeviceOption::loop_jitter: return {"--loop-jitter", "fixed:0"};
    case DeviceOption::reset_on_open: return {"--no-reset-on-open"};
  }
  return {};
}
DeviceOptions options_with(DeviceOption option) {
  DeviceOptions o;
  switch (option) {
    case DeviceOption::i2c_read_us: o.i2c_read_us = 700; break;
    case DeviceOption::i2c_jitter: o.i2c_jitter = "fixed"; break;
    case DeviceOption::pwm: o.pwm = "avr"; break;
    case DeviceOption::loop_jitter: o.loop_jitter = "fixed:0"; break;
    case DeviceOption::reset_on_open: o.reset_on_open = false; break;
  }
  return o;
}
// Parameters that make a fault valid from the command line (SPEC parameters have no default).
std::string fault_text(const FaultKind& kind) {
  std::string text = kind.name;
  for (const auto& p : kind.parameters) {
    if (p.is_spec) text += (text == kind.name ? ":" : ",") + p.key + "=fixed:10";
  }
  return text;
}

TEST(DeviceRefusals, EveryPresetRefusesEachFlagAndFaultItsDeviceLacksAndTakesTheRest) {
  const std::vector<std::string> all = presets();
  ASSERT_EQ(all.size(), 9u) << "a new preset: this test covers it by itself; update the count";
  int refused_flags = 0, refused_faults = 0;
  for (const std::string& plant : all) {
    SCOPED_TRACE(plant);
    const DeviceSpec spec = load_device_spec(plant);
    const std::vector<DeviceOption> takes = spec.options();
    for (const auto& info : device_option_catalogue()) {
      SCOPED_TRACE(info.flag);
      const bool has = std::find(takes.begin(), takes.end(), info.option) != takes.end();
      if (has) {
        EXPECT_NO_THROW((void)build_device(load_device_spec(plant), options_with(info.option)));
        continue;
      }
      std::vector<std::string> args{"serve", "--plant", plant, "--link", "/nonexistent-dir/dev.tty"};
      for (const auto& a : flag_with_value(info.option)) args.push_back(a);
      const ProcessResult r = run_hilbench(args);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find(std::string(info.name) + " (" + info.flag + "): plant " + plant + " is served as " + spec.describe() +
                           ", which does not have that setting"),
                std::string::npos)
          << r.err;
      ++refused_flags;
    }
    const std::vector<Fault> faults = spec.faults();
    for (const FaultKind& kind : fault_catalogue()) {
      SCOPED_TRACE(kind.name);
      const bool has = std::find(faults.begin(), faults.end(), kind.id) != faults.end();
      if (has && kind.id == Fault::garbage) continue;  // a one-time burst: the control channel's, not a start-up fault
      if (has) {
        DeviceOptions o;
        o.faults = {fault_text(kind)};
        EXPECT_NO_THROW((void)build_device(load_device_spec(plant), o));
        continue;
      }
      const ProcessResult r = run_hilbench({"serve", "--plant", plant, "--link", "/nonexistent-dir/dev.tty", "--fault", fault_text(kind)});
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find("fault " + kind.name + ": plant " + plant), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("has no such fault"), std::string::npos) << r.err;
      ++refused_faults;
    }
  }
  // The AeroShield takes every option and fault; the others lack some: the refusals were exercised.
  EXPECT_GT(refused_flags, 10);
  EXPECT_GT(refused_faults, 20);
}

TEST(DevicesCommand, ListsTheDeviceFilesAndShowsWhatOneTakes) {
  const ProcessResult list = run_hilbench({"devices"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  for (const std::string line : {"aeroshield   aeroshield", "balboa-text  balboa_text", "furuta       encoder_motor"}) {
    EXPECT_NE(list.out.find(line), std::string::npos) << list.out;
  }
  const ProcessResult furuta = run_hilbench({"devices", "--show", "furuta"});
  ASSERT_EQ(furuta.exit_code, 0) << furuta.err;
  EXPECT_NE(furuta.out.find("options: --loop-jitter, --no-reset-on-open\n"), std::string::npos) << furuta.out;
  EXPECT_EQ(furuta.out.find("magnet_lost"), std::string::npos) << "a Furuta has no magnet to lose";
  EXPECT_NE(furuta.out.find("uart.loop_period_us"), std::string::npos) << furuta.out;
  EXPECT_NE(furuta.out.find("timing.encoder_read_us"), std::string::npos) << furuta.out;
  const ProcessResult unknown = run_hilbench({"devices", "--show", "segway"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown device 'segway'"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace hilbench::test
