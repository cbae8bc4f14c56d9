// The report's own Balboa sketch (docs/reference/seed_002.md §5, §8.3): no inbound commands, the balancing
// controller running in loop() on millis(), "Starting" when armed and the tab-separated telemetry line
// every > 103 ms, as a periodic-tick firmware (DeviceFirmware::tick).
//
// loop() spins; its timed block runs when millis() − prev_time > 10, which on integer millis() means
// after 11 ms (≈ 91 Hz, §5.3), and the print when millis() − prev_print_time > 103. Both depend on
// millis() alone, which moves only at Timer0 overflows (every 1024 µs, sometimes by 2), so the tick
// wakes at the first overflow that makes either due, plus a uniform poll delay of one loop() pass.
//
// What Balance.cpp does is not in the report; this follows upstream Pololu's Balancer (§8.5) except
// where the firmware file says otherwise ("gyro"): upstream integrates the truncated integer deg/s rate
// over a fixed UPDATE_TIME_MS; the course's copy exports `delta_ms`, suggesting the measured step.
// The robot starts "flat on the ground" and lyingDown() seeds the angle from the accelerometer; the
// emulated plant cannot lie down, so setup() ends by seeding it the same way, wherever the body is.
#include <cmath>
#include <cstring>

#include "balboa_sensors.hpp"
#include "control_math/balboa_rocky_controller.hpp"
#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "device/config_table.hpp"
#include "device/firmware_kind.hpp"
#include "protocol/packet_layout.hpp"
#include "protocol/text_line_layout.hpp"

namespace hilbench {

namespace {

// The sketch's long (int32) accumulators, added as the AVR adds them: a sum past INT32_MAX wraps (two's
// complement) on the device, where in C++ it is undefined. fuzz_rerun_record found the integrated gyro
// angle passing INT32_MAX millidegrees in a record listened to for 5.6 hours of device time; the device
// keeps running with the wrapped value, and so does this.
std::int32_t avr_add(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}

using controllers::RockyController;
using controllers::RockySensors;

// AVR millis(): Timer0 overflows every 1024 µs and adds 1 ms plus 3/125 of one, so after n overflows
// millis() = floor(n · 128/125).
std::uint32_t millis_after_overflows(std::uint64_t n) { return static_cast<std::uint32_t>(n * 128 / 125); }

struct BalboaTextConfig : FirmwareConfig {
  double imu_read_us = 560.0, control_us = 450.0, print_us = 600.0, loop_pass_us = 30.0;
  double bootloader_ms = 0.0, settle_ms = 1000.0;
  int calibration_samples = 100;
  std::string gyro_step = "measured";  // measured: integrate over the measured delta_ms; fixed: over update_ms
  bool integer_rate = false;           // upstream's truncated integer deg/s rate
  int update_ms = 10;
  int print_interval_ms = 103;
  std::string armed_line = "Starting";
  bool resets_on_host_open = false;    // a native-USB 32U4: opening the port does not reset it
};


const ConfigTable<BalboaTextConfig> kBalboaTextTable{{
    {"timing", "imu_read_us", &BalboaTextConfig::imu_read_us, 0, kConfigMax, "us", "imu.read() over I2C (sampled in its middle)"},
    {"timing", "control_us", &BalboaTextConfig::control_us, 0, kConfigMax, "us", "the balancing law's maths"},
    {"timing", "print_us", &BalboaTextConfig::print_us, 0, kConfigMax, "us", "formatting the telemetry line"},
    {"timing", "loop_pass_us", &BalboaTextConfig::loop_pass_us, 0, kConfigMax, "us", "one idle pass of loop() (the poll delay after a Timer0 overflow)"},
    {"boot", "bootloader_ms", &BalboaTextConfig::bootloader_ms, 0, kConfigMax, "ms", "reset -> setup()"},
    {"boot", "settle_ms", &BalboaTextConfig::settle_ms, 0, kConfigMax, "ms", "balanceSetup()'s delay before the gyro calibration"},
    {"boot", "calibration_samples", &BalboaTextConfig::calibration_samples, 1, 10000, "", "gyro y reads averaged for its zero, 1 ms apart"},
    {"gyro", "step", &BalboaTextConfig::gyro_step, -INFINITY, INFINITY, "", "the integration step: measured delta_ms or the fixed update_ms", "measured|fixed"},
    {"gyro", "integer_rate", &BalboaTextConfig::integer_rate, -INFINITY, INFINITY, "", "truncate the rate to integer deg/s first, as upstream does"},
    {"", "update_ms", &BalboaTextConfig::update_ms, 1, 60000, "ms", "the timed block runs when millis() - prev_time > update_ms"},
    {"", "print_interval_ms", &BalboaTextConfig::print_interval_ms, 0, 60000, "ms", "a line is printed when millis() - prev_print_time > this"},
    {"", "armed_line", &BalboaTextConfig::armed_line, -INFINITY, INFINITY, "", "printed when the controller arms"},
    {"", "resets_on_host_open", &BalboaTextConfig::resets_on_host_open, -INFINITY, INFINITY, "", "whether a host opening the port resets the MCU"},
}};

class BalboaTextFirmware final : public DeviceFirmware {
 public:
  BalboaTextFirmware(const BalboaTextConfig& config, const FirmwareSetup& setup)
      : line_(require_line(setup.protocol)),
        imu_read_us_(config.imu_read_us),
        control_us_(config.control_us),
        print_us_(config.print_us),
        loop_pass_us_(config.loop_pass_us),
        bootloader_ms_(config.bootloader_ms),
        settle_ms_(config.settle_ms),
        calibration_samples_(config.calibration_samples),
        measured_step_(config.gyro_step == "measured"),
        integer_rate_(config.integer_rate),
        resets_on_open_(config.resets_on_host_open),
        update_ms_(static_cast<std::uint32_t>(config.update_ms)),
        print_interval_ms_(static_cast<std::uint32_t>(config.print_interval_ms)),
        armed_line_(config.armed_line) {
    const ProtocolSpec& protocol = setup.protocol;
    if (protocol.command.size() != 0) throw ConfigError(protocol.file.string() + ": command: the report's sketch reads no serial input; use \"command\": null");
    // The line's fields are sketch variables by name: the layout decides order, decimals and which.
    const auto& fields = line_.layout().fields();
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const auto v = variable(fields[i].name);
      if (!v) {
        throw ConfigError(protocol.file.string() + ": telemetry.fields[" + std::to_string(i) + "] (" + fields[i].name +
                          "): the balboa_text firmware has no such variable (it can print: " + known_variables() + ")");
      }
      printed_.push_back(*v);
    }
  }

  [[nodiscard]] std::vector<std::string> record_columns() const override { return {}; }
  [[nodiscard]] bool sends_boot_packet() const override { return false; }
  [[nodiscard]] bool resets_on_host_open() const override { return resets_on_open_; }
  [[nodiscard]] BenchNs bootloader_duration() const override { return from_ms(bootloader_ms_); }
  [[nodiscard]] BenchNs setup_duration() const override { return from_ms(settle_ms_ + calibration_samples_ + 1); }

  [[nodiscard]] std::vector<SetupStep> setup_steps() override {
    // balanceSetup(): IMU init, delay(1000) to settle, gyro y zero = mean of 100 reads 1 ms apart;
    // then the angle seed (see the file comment).
    std::vector<SetupStep> steps;
    steps.push_back({0, [this](McuPorts& ports, BenchNs t) { sensors_.zero_encoders(ports.plant_at(t)); }});
    for (int i = 0; i < calibration_samples_; ++i) {
      steps.push_back({from_ms(settle_ms_ + i), [this](McuPorts& ports, BenchNs t) {
                         gyro_total_ += sensors_.read_imu(ports.plant_at(t), ports.rng()).g[1];
                       }});
    }
    steps.push_back({from_ms(settle_ms_ + calibration_samples_), [this](McuPorts& ports, BenchNs t) {
                       gyro_zero_ = static_cast<std::int32_t>(gyro_total_ / calibration_samples_);
                       const Lsm6Sample s = sensors_.read_imu(ports.plant_at(t), ports.rng());
                       angle_mdeg_ = static_cast<std::int32_t>(std::atan2(static_cast<float>(s.a[2]), static_cast<float>(s.a[0])) * 57296.0f);
                     }});
    return steps;
  }

  void reset(McuPorts& ports, BenchNs t) override {
    PlantSimulator& plant = ports.plant_at(t);
    sensors_.bind(plant);
    BalboaSensors::set_speeds(plant, 0, 0);
    controller_ = RockyController{};
    gyro_total_ = 0;
    gyro_zero_ = 0;
    angle_mdeg_ = 0;
    last_counts_ = {0, 0};
    distance_ = {0, 0};
    speed_ = {0, 0};
    prev_time_ = 0;
    prev_print_time_ = 0;
    last_millis_ = 0;
  }

  // Never called: with no command layout the engine schedules no command cycles, and there is no boot packet.
  void cycle(McuPorts& ports, CycleIo& io) override { (void)ports, (void)io; }

  std::optional<BenchNs> first_tick(McuPorts& ports, BenchNs serial_begin) override {
    (void)ports;
    return serial_begin;  // prev_time = 0: the first loop() pass runs the timed block at once
  }

  std::optional<BenchNs> tick(McuPorts& ports, BenchNs t) override {
    const std::uint32_t cur = millis(ports, t);
    if (cur - prev_time_ > update_ms_) t = timed_block(ports, t, cur);
    if (controller_.check_shutoff()) {
      BalboaSensors::set_speeds(ports.plant_at(t), 0, 0);
      applied_ = {0, 0};
      ++trips_;
    }
    if (cur - prev_print_time_ > print_interval_ms_) {
      for (std::size_t i = 0; i < printed_.size(); ++i) line_.set_number(i, value_of(printed_[i]));
      const std::string text = line_.encode();
      t += from_us(print_us_);
      t = ports.serial_write({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, t);
      ++lines_;
      prev_print_time_ = cur;
    }
    return next_wake(ports, t);
  }

  [[nodiscard]] nlohmann::json state_json() const override {
    const RockyController& c = controller_;
    return {{"start_flag", c.start_flag}, {"start_counter", c.start_counter}, {"angle_rad", c.angle_rad},
            {"angle_rad_accum", c.angle_rad_accum}, {"del_theta", c.del_theta}, {"dist_accum", c.dist_accum},
            {"distLeft_m", c.dist_left_m}, {"distRight_m", c.dist_right_m}, {"applied_u_left", applied_[0]},
            {"applied_u_right", applied_[1]}, {"angle_mdeg", angle_mdeg_}, {"gyro_zero", gyro_zero_},
            {"updates", updates_}, {"lines", lines_}, {"arms", arms_}, {"trips", trips_}};
  }

 private:
  enum class Var { angle_rad, dist_left, dist_right, speed_left, speed_right, speed_cont, angle_accum, dist_accum, des_left, des_right };
  static std::optional<Var> variable(const std::string& name) {
    static const std::vector<std::pair<std::string, Var>> names{
        {"angle_rad", Var::angle_rad},        {"distLeft_m", Var::dist_left},     {"distRight_m", Var::dist_right},
        {"speedL", Var::speed_left},          {"speedR", Var::speed_right},       {"speedCont", Var::speed_cont},
        {"angle_rad_accum", Var::angle_accum}, {"dist_accum", Var::dist_accum},    {"desSpeedL", Var::des_left},
        {"desSpeedR", Var::des_right}};
    for (const auto& [n, v] : names) {
      if (n == name) return v;
    }
    return std::nullopt;
  }
  static std::string known_variables() {
    return "angle_rad, distLeft_m, distRight_m, speedL, speedR, speedCont, angle_rad_accum, dist_accum, desSpeedL, desSpeedR";
  }
  [[nodiscard]] double value_of(Var v) const {
    const RockyController& c = controller_;
    switch (v) {
      case Var::angle_rad: return c.angle_rad;
      case Var::dist_left: return c.dist_left_m;
      case Var::dist_right: return c.dist_right_m;
      case Var::speed_left: return c.speed_left_m_s;
      case Var::speed_right: return c.speed_right_m_s;
      case Var::speed_cont: return c.speed_cont;
      case Var::angle_accum: return c.angle_rad_accum;
      case Var::dist_accum: return c.dist_accum;
      case Var::des_left: return c.des_speed_left;
      case Var::des_right: return c.des_speed_right;
    }
    return 0.0;
  }

  static TextLine require_line(const ProtocolSpec& protocol) {
    if (!protocol.telemetry_line) {
      throw ConfigError(protocol.file.string() + ": telemetry: the balboa_text firmware prints a text line; declare \"format\": \"text\"");
    }
    return TextLine(*protocol.telemetry_line);
  }

  static std::uint32_t millis(McuPorts& ports, BenchNs t) { return millis_after_overflows(ports.micros(t) >> 10); }

  // UpdateSensors + the sketch's timed block; returns the MCU time when it is done.
  BenchNs timed_block(McuPorts& ports, BenchNs t, std::uint32_t cur) {
    ++updates_;
    const std::uint32_t delta_ms = cur - last_millis_;
    last_millis_ = cur;
    // balanceUpdateSensors(): imu.read() over I²C (sampled in its middle), then the encoders.
    const PlantSimulator& plant = ports.plant_at(t + from_us(imu_read_us_ * 0.5));
    const Lsm6Sample imu = sensors_.read_imu(plant, ports.rng());
    const auto counts = sensors_.read_encoders(plant);
    t += from_us(imu_read_us_);
    const std::int32_t raw_rate = imu.g[1] - gyro_zero_;
    const std::uint32_t step_ms = measured_step_ ? delta_ms : update_ms_;
    std::int32_t rate_mdeg_s = 0;
    if (integer_rate_) {
      rate_mdeg_s = static_cast<std::int16_t>(raw_rate / 29) * 1000;  // upstream: int16 deg/s, truncated
    } else {
      rate_mdeg_s = raw_rate * 1000 / 29;
    }
    angle_mdeg_ = avr_add(angle_mdeg_, static_cast<std::int32_t>(static_cast<std::int64_t>(rate_mdeg_s) * step_ms / 1000));
    for (std::size_t i = 0; i < 2; ++i) {
      // Balboa32U4Encoders keeps 16-bit counters; integrateEncoders() accumulates their deltas.
      const auto now16 = static_cast<std::int16_t>(counts[i]);
      speed_[i] = static_cast<std::int16_t>(now16 - last_counts_[i]);
      last_counts_[i] = now16;
      distance_[i] = avr_add(distance_[i], speed_[i]);
    }
    if (imu.a[0] < 0) {
      // lyingDown(): motors off, distances zero, and the angle re-seeded when the body is nearly still.
      BalboaSensors::set_speeds(ports.plant_at(t), 0, 0);
      applied_ = {0, 0};
      distance_ = {0, 0};
      if (std::abs(raw_rate / 29) < 2) {
        angle_mdeg_ = static_cast<std::int32_t>(std::atan2(static_cast<float>(imu.a[2]), static_cast<float>(imu.a[0])) * 57296.0f);
      }
    }
    RockySensors in{angle_mdeg_, distance_[0], distance_[1], speed_[0], speed_[1]};
    const RockyController::Step s = controller_.update(in);
    if (s.armed_now) {
      distance_ = {0, 0};  // balanceResetEncoders()
      ++arms_;
      const std::string text = armed_line_ + line_.layout().terminator();
      t = ports.serial_write({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, t);
    }
    t += from_us(control_us_);
    if (s.drive) {
      BalboaSensors::set_speeds(ports.plant_at(t), s.left, s.right);
      applied_ = {static_cast<double>(s.left), static_cast<double>(s.right)};
    }
    prev_time_ = cur;
    return t;
  }

  // The first Timer0 overflow after t at which millis() makes the timed block or the print due.
  BenchNs next_wake(McuPorts& ports, BenchNs t) {
    const std::uint32_t m = ports.micros(t);
    std::uint64_t n = (m >> 10) + 1;
    for (int guard = 0; guard < 200000; ++guard, ++n) {
      const std::uint32_t ms_now = millis_after_overflows(n);
      if (ms_now - prev_time_ > update_ms_ || ms_now - prev_print_time_ > print_interval_ms_) break;
    }
    const BenchNs overflow_at = t + static_cast<BenchNs>(n * 1024 - m) * kNsPerUs;
    return overflow_at + from_us(ports.rng().uniform(0.0, loop_pass_us_));
  }

  TextLine line_;
  double imu_read_us_, control_us_, print_us_, loop_pass_us_;
  double bootloader_ms_, settle_ms_;
  int calibration_samples_;
  bool measured_step_, integer_rate_, resets_on_open_;
  std::uint32_t update_ms_, print_interval_ms_;
  std::string armed_line_;
  std::vector<Var> printed_;

  BalboaSensors sensors_;
  RockyController controller_;
  std::int64_t gyro_total_ = 0;
  std::int32_t gyro_zero_ = 0, angle_mdeg_ = 0;
  std::array<std::int16_t, 2> last_counts_{};
  std::array<std::int32_t, 2> distance_{};
  std::array<std::int16_t, 2> speed_{};
  std::array<double, 2> applied_{};
  std::uint32_t prev_time_ = 0, prev_print_time_ = 0, last_millis_ = 0;
  std::uint64_t updates_ = 0, lines_ = 0, arms_ = 0, trips_ = 0;
};

HILBENCH_REGISTRATION = FirmwareRegistry::instance().add(firmware_kind<BalboaTextConfig>({
    .name = "balboa_text",
    .summary = "the Balboa report's own sketch: no commands, the balancing law on board, a text line every > 103 ms",
    .table = kBalboaTextTable,
    .takes_commands = false,
    .resets_on_host_open = [](const BalboaTextConfig& c) { return c.resets_on_host_open; },
    .create = [](const BalboaTextConfig& config, const FirmwareSetup& setup) -> std::unique_ptr<DeviceFirmware> {
      return std::make_unique<BalboaTextFirmware>(config, setup);
    },
}));

}  // namespace

}  // namespace hilbench
