#include "device.hpp"

#include <algorithm>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "mcu/device_firmware.hpp"
#include "plant/integrator_settings.hpp"
#include "record_header.hpp"

namespace hilbench {

namespace {

std::string option_name(DeviceOption o) {
  const DeviceOptionInfo& info = device_option_info(o);
  return std::string(info.name) + " (" + info.flag + ")";
}

// Every option given must be one the device declares: a flag that would do nothing is refused.
void refuse_foreign_options(const DeviceSpec& spec, const DeviceOptions& options) {
  const std::vector<DeviceOption> takes = spec.options();
  for (const DeviceOption o : options.given()) {
    if (std::find(takes.begin(), takes.end(), o) != takes.end()) continue;
    const std::string has = takes.empty() ? std::string("none of them") : join(takes, option_name);
    throw ConfigError(option_name(o) + ": plant " + spec.plant.name + " is served as " + spec.describe() +
                      ", which does not have that setting; of the device options it takes: " + has);
  }
}

}  // namespace

std::string FirmwareSetup::source(bool given, const std::string& flag, const char* section, const char* key) const {
  if (given) return flag;
  const auto s = file.find(section);
  if (s != file.end() && s->is_object() && s->contains(key)) return where.substr(0, where.size() - 1);  // "FILE:" -> "FILE"
  return "built-in";
}

Device::Device(DeviceSpec spec, FaultSet faults) : spec_(std::move(spec)), faults_(std::move(faults)) {}

Device::~Device() = default;

std::vector<EffectiveSetting> Device::settings() const {
  std::vector<EffectiveSetting> out = engine_settings_;
  for (auto& s : engine_->firmware().settings()) out.push_back(std::move(s));
  return out;
}

std::string Device::settings_text() const {
  return join(settings(), [](const EffectiveSetting& s) { return s.name + "=" + s.value + " (" + s.source + ")"; });
}

nlohmann::json Device::describe() const {
  nlohmann::json settings = nlohmann::json::array();
  for (const auto& s : this->settings()) settings.push_back({{"name", s.name}, {"value", s.value}, {"source", s.source}});
  return {{"name", spec_.device},
          {"firmware", spec_.firmware->name},
          {"protocol", spec_.protocol.name},
          {"description", spec_.description},
          {"drawing", {{"kind", spec_.drawing.kind}, {"angle", spec_.drawing.angle}, {"arm", spec_.drawing.arm}}},
          {"settings", settings}};
}

std::unique_ptr<Device> build_device(DeviceSpec spec, const DeviceOptions& options, const std::filesystem::path& record,
                                     RecordTimebase timebase) {
  refuse_foreign_options(spec, options);
  // The plant as its file gave it (the integrator override is among the options, reapplied by a rerun).
  nlohmann::json header = record.empty() ? nlohmann::json() : record_header(spec, options);
  if (!options.integrator.empty()) {
    nlohmann::json merged = to_json(spec.plant.integrator);
    merged.merge_patch(options.integrator);
    spec.plant.integrator = parse_integrator_settings(merged, "integrator override");
  }
  const std::string where = spec.device_file.string() + ":";
  auto firmware = spec.firmware->create(FirmwareSetup{spec.protocol, *spec.firmware_config, options, spec.device_json, where});

  // The engine's own settings: the line speed and the loop's poll delay (uniform over one loop period, as
  // Serial.available() is polled once per pass, seed 1.2.1), unless the options say otherwise.
  EngineOptions eo;
  eo.reset_on_open = options.reset_on_open.value_or(true);
  eo.boot_ms = options.boot_ms;
  eo.micros_start_us = options.micros_start_us;
  eo.seed = options.seed;
  eo.baud = options.baud.value_or(spec.protocol.baud);
  eo.lockstep_ts_s = options.lockstep_ts_s;
  eo.uart = spec.uart;
  const double period = spec.uart.loop_period_us;
  eo.poll_delay = options.loop_jitter ? JitterSpec::parse(*options.loop_jitter, period, device_option_info(DeviceOption::loop_jitter).flag)
                                      : JitterSpec::uniform(0.0, period);
  std::vector<EffectiveSetting> engine_settings{
      {"baud", options.baud_auto ? "auto (from " + std::to_string(eo.baud) + ")" : std::to_string(eo.baud),
       options.baud_auto || options.baud ? "--baud" : spec.protocol.file.string()}};
  if (spec.takes_commands()) {
    const bool in_file = spec.device_json.contains("uart") && spec.device_json.at("uart").contains("loop_period_us");
    engine_settings.push_back({"loop_jitter", options.loop_jitter ? *options.loop_jitter : eo.poll_delay.describe(),
                               options.loop_jitter ? "--loop-jitter" : in_file ? spec.device_file.string() : "built-in"});
  }

  const std::string description = "plant " + spec.plant.name + " (" + spec.describe() + ")";
  FaultSet faults(spec.faults(), description);
  for (const std::string& text : options.faults) {
    if (text.rfind("garbage", 0) == 0) throw ConfigError("--fault garbage: a one-time burst; inject it through the control channel");
    faults.activate_from_text(text);
  }

  std::unique_ptr<PlantModel> model = std::move(spec.plant.model);
  const IntegratorSettings integrator = spec.plant.integrator;
  std::unique_ptr<Device> device(new Device(std::move(spec), std::move(faults)));
  device->plant_ = std::make_unique<PlantSimulator>(std::move(model), integrator);
  device->engine_ = std::make_unique<McuEngine>(device->spec_.protocol, std::move(firmware), *device->plant_, eo);
  device->engine_->set_faults(&device->faults_);
  device->engine_settings_ = std::move(engine_settings);
  if (!record.empty()) {
    device->recorder_ = std::make_unique<PacketRecorder>(record, device->spec_.protocol, device->engine_->record_columns(), timebase.wall_epoch_ns,
                                                         timebase.model_epoch_ns, std::move(header));
    device->engine_->set_input_sink(device->recorder_.get());
  }
  return device;
}

}  // namespace hilbench
