#pragma once
// Faults injected on purpose (ArduPilot SITL's SIM_* parameters, as a set of named faults). Declared
// once as data — name, layer, parameters with ranges — so the command line (--fault name:key=value,...),
// the control channel ({"cmd":"fault","name":...}) and `state` all share one validation. Code refers
// to a fault by its Fault value, never by a string literal. A device's FaultSet knows which faults that
// device has (its firmware declares them; the wire faults are serve's, for every device) and refuses the
// others by name: a Furuta has no magnet to lose.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/jitter_spec.hpp"

namespace hilbench {

enum class Fault {
  rx_drop, tx_drop, rx_corrupt, tx_corrupt, reply_delay, garbage,          // wire (serve)
  sensor_stuck, sensor_noise, sensor_offset, i2c_failure, magnet_lost,     // sensor (firmware)
  thrust_scale, pwm_stuck,                                                 // actuator (firmware)
  i2c_delay,                                                               // timing (firmware)
  loop_jitter,                                                             // timing (engine: devices that read commands)
};

struct FaultParameter {
  std::string key;
  double min = 0.0, max = 1.0;
  double fallback = 0.0;      // used when the key is not given
  bool is_spec = false;       // a jitter SPEC string instead of a number
  std::string meaning;
};

struct FaultKind {
  Fault id;
  std::string name;
  std::string layer;  // wire, sensor, actuator, timing
  std::string meaning;
  std::vector<FaultParameter> parameters;
};

[[nodiscard]] const std::vector<FaultKind>& fault_catalogue();
[[nodiscard]] const FaultKind& fault_kind(Fault fault);
// The wire faults serve applies to any device's bytes.
[[nodiscard]] std::vector<Fault> wire_faults();

struct ActiveFault {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> specs;
  [[nodiscard]] double number(const std::string& key) const { return numbers.at(key); }
};

class FaultSet {
 public:
  // Every fault of the catalogue (checks and tests that need no device).
  FaultSet();
  // The faults of one device; `device` names it in refusals ("device furuta-seed000 (firmware encoder_motor)").
  FaultSet(std::vector<Fault> supported, std::string device);

  // Validates and activates (replacing an active fault of the same name). ConfigError naming the
  // fault and key otherwise, or that this device has no such fault.
  void activate(const std::string& name, const nlohmann::json& parameters);
  // --fault name:key=value,key=value
  void activate_from_text(const std::string& text);
  bool clear(const std::string& name);  // false if it was not active; ConfigError if unknown
  // The active fault's parameters, or nullptr.
  [[nodiscard]] const ActiveFault* find(Fault fault) const;
  [[nodiscard]] bool active(Fault fault) const { return find(fault) != nullptr; }
  [[nodiscard]] bool supports(Fault fault) const;
  [[nodiscard]] const std::vector<Fault>& supported() const { return supported_; }
  [[nodiscard]] nlohmann::json to_json() const;
  // Incremented on every change, so layers can refresh cached settings cheaply.
  [[nodiscard]] std::uint64_t generation() const { return generation_; }
  // Checks a one-time fault's parameters (garbage) without activating it; returns them with defaults.
  [[nodiscard]] ActiveFault validate(const std::string& name, const nlohmann::json& parameters) const;

 private:
  const FaultKind& supported_kind(const std::string& name) const;
  std::vector<Fault> supported_;
  std::string device_;
  std::map<Fault, ActiveFault> active_;
  std::uint64_t generation_ = 0;
};

// A fault's SPEC parameter as a JitterSpec, re-parsed only when the fault set changes (the hot paths
// that use it run once per command).
class LiveSpec {
 public:
  explicit LiveSpec(Fault fault) : fault_(fault) {}
  // The fault's spec while it is active, else `otherwise`.
  [[nodiscard]] const JitterSpec& get(const FaultSet& faults, const JitterSpec& otherwise);
  [[nodiscard]] bool active(const FaultSet& faults) { return &get(faults, none_) != &none_; }

 private:
  Fault fault_;
  std::uint64_t seen_ = ~0ull;
  std::optional<JitterSpec> spec_;
  JitterSpec none_;
};

}  // namespace hilbench
