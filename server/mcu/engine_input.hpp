#pragma once
// What drives an MCU engine from outside, one call at a time: power, the host's open and close, a reset,
// host bytes, a listening host's clock, a line-speed change, and edits of the device from outside the
// wire (control requests, a scenario placing the rig). Given the device's files and options, the engine
// is a deterministic function of this sequence: a packet record journals it ("# in" lines), and
// `hilbench rerun` feeds it back to reproduce every packet.
//
// `horizon` is how far the engine had already run (the largest run_until so far) when the input came:
// in real clock the engine runs ahead of the wall, so an input meets loop iterations already computed.
// Running a rerun's engine to the same horizon first makes it meet exactly the same ones.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bench_time.hpp"

namespace hilbench {

struct EngineInput {
  enum class Kind { power_on, host_opened, host_closed, reset, receive, receive_lockstep, listen_until, set_baud, edit };
  Kind kind = Kind::power_on;
  BenchNs t = 0;                    // the input's bench time (receive: the estimated start of the host's write)
  BenchNs horizon = 0;
  std::vector<std::uint8_t> bytes;  // receive, receive_lockstep
  BenchNs seen_wall = 0;            // receive, receive_lockstep
  long baud = 0;                    // set_baud
  nlohmann::json edit;              // edit: {"control": REQUEST} or {"state": [x...]}
};

[[nodiscard]] const char* engine_input_name(EngineInput::Kind kind);

class EngineInputSink {
 public:
  virtual ~EngineInputSink() = default;
  virtual void input(const EngineInput& in) = 0;
};

}  // namespace hilbench
