// hilbench tap: sits on a real rig's serial line between its host and the board, and records the
// exchange as a packet record that `hilbench identify` can turn into the unit's own preset.
#include <iostream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "device/device_spec.hpp"
#include "tap/tap_session.hpp"

namespace hilbench {
namespace {

int run_tap(const cli::ParsedOptions& options) {
  const DeviceSpec spec = load_device_spec(options.get("plant"));
  TapOptions tap;
  tap.device_tty = options.get("device");
  tap.link = options.get("link");
  if (const std::string baud = options.get("baud"); baud != "auto") {
    const long long value = options.get_integer("baud");
    if (value <= 0) throw cli::UsageError("hilbench tap: --baud must be a positive speed or auto");
    tap.fixed_baud = static_cast<long>(value);
  }
  if (options.has("record")) tap.record = options.get("record");
  TapSession session(spec, tap);
  std::cout << "ready " << session.describe() << " (tap of " << tap.device_tty << ", " << spec.describe() << ", protocol "
            << spec.protocol.name << ", " << (tap.fixed_baud ? std::to_string(*tap.fixed_baud) + " baud" : std::string("baud auto")) << ")"
            << std::endl;
  const TapOutcome outcome = session.run();
  std::cout << "stopped " << outcome.stats.dump() << std::endl;
  return outcome.exit_code;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "tap",
    .summary = "pass a real device's serial line through a pty unchanged and record the exchange as a packet record",
    .required = {"device", "link"},
    .description = "The host opens --link exactly as it would open the board; its open and close, and the speed it sets (--baud auto),\n"
                   "are carried to --device. The record (--record) is decoded by the protocol of --plant's device, with host-side\n"
                   "times, and says it is a tap record (hilbench rerun refuses it: there is no engine journal to replay).\n"
                   "Runs until SIGINT/SIGTERM (exit 0) or until the device vanishes (exit 1, the record complete).",
    .options = {{"device", "TTY", "the real device's serial port (/dev/ttyACM0, or another hilbench serve's pty)", ""},
                {"baud", "N|auto", "the device's fixed speed, or auto: set the host's speed on the device", "auto"},
                {"link", "PATH", "pty symlink the host opens", ""},
                {"record", "FILE.csv", "write a packet record of the exchange", ""},
                {"plant", "NAME", "preset whose device protocol decodes the record", "aeroshield"}},
    .run = run_tap,
});

}  // namespace
}  // namespace hilbench
