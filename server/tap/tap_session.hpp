#pragma once
// `hilbench tap`: a transparent pass-through between a host, which opens our pty exactly as it would
// open the board, and a real device's tty. Bytes go through unchanged both ways; the host's open and
// close become an open and close of the device (so a USB Uno resets through DTR as it would without the
// tap) and the speed it sets is set on the device (--baud auto) or checked against the device's fixed
// speed; the exchange is recorded as a packet record (mcu/packet_recorder.hpp) marked "source": "tap",
// decoded by the device's protocol layout, with host-side times.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "device/device_spec.hpp"

namespace hilbench {

struct TapOptions {
  std::string device_tty;          // the real device (or another hilbench serve's pty)
  std::string link;                // the pty symlink the host opens
  std::optional<long> fixed_baud;  // none: follow the host's speed (--baud auto)
  std::optional<std::filesystem::path> record;
};

struct TapOutcome {
  int exit_code = 0;    // 0 stopped by a signal; 1 the device vanished or could not be opened
  nlohmann::json stats;
};

class TapSession {
 public:
  TapSession(const DeviceSpec& spec, TapOptions options);
  ~TapSession();
  TapSession(const TapSession&) = delete;
  TapSession& operator=(const TapSession&) = delete;

  // "LINK -> /dev/pts/N" for the ready line.
  [[nodiscard]] std::string describe() const;
  // Runs until SIGINT/SIGTERM or until the device vanishes.
  TapOutcome run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hilbench
