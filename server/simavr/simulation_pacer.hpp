#pragma once
// How far `hilbench firmware` may run the AVR before it looks at the host again, and at which simulated
// instant a host byte enters the UART:
//   - real clock: simulated time follows the wall. A simulation that fell behind (a loaded machine) does
//     not race to catch up, which would compress the firmware's own schedule (a controller's 20 ms loop
//     would run every few ms of wall time): beyond a lag bound the clock slips, so simulated time runs
//     slow, never fast. A host byte goes in at once.
//   - lockstep: the host's bytes are grouped by count (group_bytes, a command) into slots ts apart from
//     the firmware's first UART byte since reset, so the same byte stream always gets the same times
//     however the OS chunks it; the AVR runs freely up to the next slot.
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "device/device_options.hpp"

namespace hilbench {

class SimulationPacer {
 public:
  static constexpr std::int64_t kNever = INT64_MAX;

  SimulationPacer(ClockMode clock, double ts_s, std::size_t group_bytes);

  [[nodiscard]] bool real() const { return clock_ == ClockMode::real; }
  void start();                               // simulated 0 is the wall's now
  void after_reset();                         // lockstep slots start again at the firmware's first byte
  void firmware_sent(std::int64_t first_ns);  // a UART byte at that simulated instant
  // The simulated instant the AVR may run to from `now`. `free`: lockstep with nothing to wait for (the
  // in-process device runs on simavr's clock too).
  [[nodiscard]] std::int64_t horizon(std::int64_t now, bool free);
  // The monotonic instant to wait for host events until, when the horizon has been reached.
  [[nodiscard]] std::int64_t wake_at(std::int64_t now) const;
  // The simulated instant a host byte read now enters the UART receiver.
  [[nodiscard]] std::int64_t arrival(std::int64_t now);
  void add_stats(nlohmann::json& j) const;

 private:
  [[nodiscard]] std::int64_t wall_horizon(std::int64_t now);
  [[nodiscard]] std::int64_t slot_start(std::uint64_t byte_index) const;

  ClockMode clock_;
  std::int64_t ts_ns_;
  std::size_t group_bytes_;
  std::int64_t epoch_ = 0;          // real clock: wall time at simulated time 0 (moves when the clock slips)
  std::int64_t max_lag_ns_ = 0;
  std::int64_t slipped_ns_ = 0;     // real clock: wall time the simulation could not keep up with
  bool lag_warned_ = false;
  std::int64_t origin_ = -1;        // lockstep: the firmware's first UART byte since reset
  std::uint64_t host_bytes_ = 0;    // lockstep: host bytes since then
  std::int64_t next_slot_free_ = 0;
};

}  // namespace hilbench
