#include "fault_set.hpp"

#include <algorithm>
#include <sstream>

#include "core/config_error.hpp"
#include "core/jitter_spec.hpp"
#include "core/text.hpp"

namespace hilbench {

const std::vector<FaultKind>& fault_catalogue() {
  static const std::vector<FaultKind> catalogue{
      {Fault::rx_drop, "rx_drop", "wire", "host->MCU bytes lost on the wire", {{"p", 0, 1, 0.01, false, "probability per byte"}}},
      {Fault::tx_drop, "tx_drop", "wire", "MCU->host bytes lost on the wire", {{"p", 0, 1, 0.01, false, "probability per byte"}}},
      {Fault::rx_corrupt, "rx_corrupt", "wire", "host->MCU bytes with one bit flipped", {{"p", 0, 1, 0.01, false, "probability per byte"}}},
      {Fault::tx_corrupt, "tx_corrupt", "wire", "MCU->host bytes with one bit flipped", {{"p", 0, 1, 0.01, false, "probability per byte"}}},
      {Fault::reply_delay, "reply_delay", "wire", "extra delay before each reply leaves", {{"spec", 0, 0, 0, true, "jitter SPEC in microseconds"}}},
      {Fault::garbage, "garbage", "wire", "a burst of random bytes into the MCU's RX, once", {{"bytes", 1, 4096, 16, false, "how many"}}},
      {Fault::sensor_stuck, "sensor_stuck", "sensor", "the angle reading freezes at its current value", {}},
      {Fault::sensor_noise, "sensor_noise", "sensor", "additive Gaussian noise on the sensed angle", {{"sd_deg", 0, 90, 0.5, false, "standard deviation, degrees"}}},
      {Fault::sensor_offset, "sensor_offset", "sensor", "constant offset on the sensed angle", {{"deg", -360, 360, 1.0, false, "degrees"}}},
      {Fault::i2c_failure, "i2c_failure", "sensor", "the AS5600 read fails (no ACK); the library returns 0xFFFF", {}},
      {Fault::magnet_lost, "magnet_lost", "sensor", "STATUS without the magnet-detected bit; the angle output holds", {}},
      {Fault::thrust_scale, "thrust_scale", "actuator", "a weak or dead motor", {{"scale", 0, 1, 0.5, false, "thrust multiplier"}}},
      {Fault::pwm_stuck, "pwm_stuck", "actuator", "the PWM output stuck at a value", {{"value", 0, 255, 0, false, "PWM byte"}}},
      {Fault::i2c_delay, "i2c_delay", "timing", "the I2C read duration, changed live", {{"spec", 0, 0, 0, true, "jitter SPEC in microseconds"}}},
      {Fault::loop_jitter, "loop_jitter", "timing", "the loop-poll delay, changed live", {{"spec", 0, 0, 0, true, "jitter SPEC in microseconds"}}},
  };
  return catalogue;
}

const FaultKind& fault_kind(Fault fault) {
  for (const auto& k : fault_catalogue()) {
    if (k.id == fault) return k;
  }
  throw std::logic_error("fault without a catalogue entry");
}

std::vector<Fault> wire_faults() {
  return {Fault::rx_drop, Fault::tx_drop, Fault::rx_corrupt, Fault::tx_corrupt, Fault::reply_delay, Fault::garbage};
}

namespace {
const FaultKind& kind_of(const std::string& name) {
  for (const auto& k : fault_catalogue()) {
    if (k.name == name) return k;
  }
  throw ConfigError("unknown fault '" + name + "' (known: " + join(fault_catalogue(), [](const auto& k) { return k.name; }) + ")");
}

std::vector<Fault> every_fault() {
  std::vector<Fault> out;
  for (const auto& k : fault_catalogue()) out.push_back(k.id);
  return out;
}
}  // namespace

FaultSet::FaultSet() : supported_(every_fault()) {}

FaultSet::FaultSet(std::vector<Fault> supported, std::string device) : supported_(std::move(supported)), device_(std::move(device)) {}

bool FaultSet::supports(Fault fault) const { return std::find(supported_.begin(), supported_.end(), fault) != supported_.end(); }

const FaultKind& FaultSet::supported_kind(const std::string& name) const {
  const FaultKind& kind = kind_of(name);
  if (!supports(kind.id)) {
    throw ConfigError("fault " + name + ": " + (device_.empty() ? std::string("this device") : device_) + " has no such fault (" +
                      kind.meaning + "); it has: " + join(supported_, [](Fault f) { return fault_kind(f).name; }));
  }
  return kind;
}

ActiveFault FaultSet::validate(const std::string& name, const nlohmann::json& parameters) const {
  const FaultKind& kind = supported_kind(name);
  if (!parameters.is_object()) throw ConfigError("fault " + name + ": expected an object of parameters");
  ActiveFault fault;
  for (const auto& [key, value] : parameters.items()) {
    const auto it = std::find_if(kind.parameters.begin(), kind.parameters.end(), [&wanted = key](const auto& p) { return p.key == wanted; });
    if (it == kind.parameters.end()) {
      const std::string known = join(kind.parameters, [](const auto& p) { return p.key; });
      throw ConfigError("fault " + name + "." + key + ": unknown parameter (" + (known.empty() ? "it takes none" : "known: " + known) + ")");
    }
    if (it->is_spec) {
      if (!value.is_string()) throw ConfigError("fault " + name + "." + key + ": expected a SPEC string such as \"uniform:0:50\"");
      (void)JitterSpec::parse(value.get<std::string>(), 0.0, "fault " + name + "." + key);
      fault.specs[key] = value.get<std::string>();
    } else {
      if (!value.is_number()) throw ConfigError("fault " + name + "." + key + ": expected a number, got " + value.dump());
      const double v = value.get<double>();
      if (!(v >= it->min && v <= it->max)) {
        throw ConfigError("fault " + name + "." + key + ": " + format_number(v) + " is out of range [" + format_number(it->min) + ", " +
                          format_number(it->max) + "]");
      }
      fault.numbers[key] = v;
    }
  }
  for (const auto& p : kind.parameters) {
    if (p.is_spec && !fault.specs.contains(p.key)) throw ConfigError("fault " + name + "." + p.key + ": missing key (" + p.meaning + ")");
    if (!p.is_spec && !fault.numbers.contains(p.key)) fault.numbers[p.key] = p.fallback;
  }
  return fault;
}

void FaultSet::activate(const std::string& name, const nlohmann::json& parameters) {
  ActiveFault fault = validate(name, parameters);
  active_[kind_of(name).id] = std::move(fault);
  ++generation_;
}

void FaultSet::activate_from_text(const std::string& text) {
  // name:key=value,key=value  (values are numbers, or SPEC strings for SPEC parameters)
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  const FaultKind& kind = supported_kind(name);
  nlohmann::json parameters = nlohmann::json::object();
  if (colon != std::string::npos) {
    std::stringstream in(text.substr(colon + 1));
    for (std::string item; std::getline(in, item, ',');) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) throw ConfigError("--fault " + text + ": '" + item + "' is not key=value");
      const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
      const auto it = std::find_if(kind.parameters.begin(), kind.parameters.end(), [&](const auto& p) { return p.key == key; });
      if (it != kind.parameters.end() && !it->is_spec) {
        const auto number = parse_finite_double(value);
        if (!number) throw ConfigError("--fault " + text + ": " + key + "='" + value + "' is not a number");
        parameters[key] = *number;
      } else {
        parameters[key] = value;
      }
    }
  }
  activate(name, parameters);
}

bool FaultSet::clear(const std::string& name) {
  const bool was = active_.erase(kind_of(name).id) > 0;
  if (was) ++generation_;
  return was;
}

const ActiveFault* FaultSet::find(Fault fault) const {
  const auto it = active_.find(fault);
  return it == active_.end() ? nullptr : &it->second;
}

nlohmann::json FaultSet::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [id, fault] : active_) {
    nlohmann::json p = nlohmann::json::object();
    for (const auto& [k, v] : fault.numbers) p[k] = v;
    for (const auto& [k, v] : fault.specs) p[k] = v;
    out[fault_kind(id).name] = p;
  }
  return out;
}

const JitterSpec& LiveSpec::get(const FaultSet& faults, const JitterSpec& otherwise) {
  if (faults.generation() != seen_) {
    seen_ = faults.generation();
    spec_.reset();
    if (const ActiveFault* fault = faults.find(fault_)) {
      spec_ = JitterSpec::parse(fault->specs.at("spec"), 0.0, "fault " + fault_kind(fault_).name + ".spec");
    }
  }
  return spec_ ? *spec_ : otherwise;
}

}  // namespace hilbench
