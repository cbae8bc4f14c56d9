#pragma once
// What `hilbench serve` (and a scenario, and a lab seat) asks of one session: which plant, the device's
// options (device/device_options.hpp: values the device's files own are optional there), and the
// session's own: transport, clock, record, control channel, dashboard.
#include <memory>
#include <string>

#include "device/device_options.hpp"
#include "realtime/byte_releaser.hpp"

namespace hilbench {

class ReleaseService;

struct ServeOptions {
  std::string plant = "aeroshield";
  DeviceOptions device;
  std::string link;          // pty symlink; default ./<plant>.tty
  std::string attach;        // existing tty
  std::string tcp;           // HOST:PORT
  std::string rfc2217;       // HOST:PORT
  ClockMode clock = ClockMode::real;
  double ts_s = 0.02;        // lockstep: the host's sample period
  std::string record;        // packet record file; "" = none
  std::string vcd;           // --vcd trace file (serve/serve_trace.hpp); "" = none
  std::string vcd_signals;   // its signal groups; "" = all
  bool realtime = true;      // try SCHED_FIFO + mlockall
  Pacing pacing = Pacing::precise;  // real clock: how reply bytes are released (realtime/byte_releaser.hpp)
  std::shared_ptr<ReleaseService> shared_release;  // batched: a lab's one release thread; null: the session's own
  std::string control;       // HOST:PORT of the JSON control channel; "" = off
  std::string control_token;
  std::string teacher_token; // a lab's token, accepted besides control_token (the teacher opens every seat)
  std::string http;          // HOST:PORT of the web dashboard; "" = off
  double http_rate_hz = 60;  // dashboard state frames per second
};

}  // namespace hilbench
