#pragma once
// The control channel's commands (and the dashboard's actions, which are the same requests) as a table:
// each command's name, the keys its request may have, and its handler. Changing the running device from
// outside is one of these, whichever front end asked; the table is also what `unknown cmd` lists.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bench_time.hpp"
#include "device/device.hpp"

namespace hilbench {

// What a command may do to the session it runs in.
class ControlTarget {
 public:
  virtual ~ControlTarget() = default;
  [[nodiscard]] virtual Device& device() = 0;
  // Advances the plant to the present (never back) and returns its time, so an edit happens now.
  virtual double plant_now_s() = 0;
  [[nodiscard]] virtual nlohmann::json state() = 0;
  // Resets the MCU now (its reset line, as the board's button does); returns when, in bench time.
  virtual BenchNs reset_mcu() = 0;
  // A one-time burst of random bytes into the MCU's receiver.
  virtual void inject_garbage(std::size_t count) = 0;
  // The timing statistics start again from now (not an input of the device: never journaled).
  virtual void reset_timing() {}
};

struct ControlCommand {
  std::string name;
  std::optional<std::vector<std::string>> keys;  // the request's keys besides "cmd"; nullopt: the handler checks them
  std::string summary;
  std::function<nlohmann::json(const nlohmann::json& request, ControlTarget& target)> handle;
};

[[nodiscard]] const std::vector<ControlCommand>& control_commands();

// One request (already past the envelope's checks): finds the command, checks its keys, runs it.
// ConfigError naming the command and key on a bad request.
[[nodiscard]] nlohmann::json run_control_command(const nlohmann::json& request, ControlTarget& target);

}  // namespace hilbench
