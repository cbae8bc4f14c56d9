#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hilbench {

enum class ClockMode { real, lockstep };

struct ServeOptions {
  std::string plant = "aeroshield";
  std::string link;          // pty symlink; default ./<plant>.tty
  std::string attach;        // existing tty
  std::string tcp;           // HOST:PORT
  long baud = 0;            // 0: the protocol file's (AeroShield 250000); with baud_auto, until the host sets one
  bool baud_auto = false;
  double boot_ms = 2000.0;
  bool reset_on_open = true;
  ClockMode clock = ClockMode::real;
  double ts_s = 0.02;
  std::uint64_t seed = 1;
  std::uint32_t micros_start_us = 0;
  std::string record;
  std::string i2c_us;
  std::string i2c_jitter;
  std::string loop_jitter;
  std::string pwm_mode;
  bool realtime = true;      // try SCHED_FIFO + mlockall
  std::string control;       // HOST:PORT of the JSON control channel; "" = off
  std::string control_token;
  std::string http;          // HOST:PORT of the web dashboard; "" = off
  double http_rate_hz = 60;  // dashboard state frames per second
  std::vector<std::string> faults;  // --fault name:key=value,...
  // Keys of the plant file's "integrator" object to replace (--integrator, a scenario's overrides).
  nlohmann::json integrator_override = nlohmann::json::object();
};

}  // namespace hilbench
