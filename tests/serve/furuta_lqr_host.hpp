#pragma once
// A rotary-pendulum host as a lab would write it, for tests over a real pty: it knows only the wire
// layout and its encoders, turns the counters into angles (the counters were zeroed where the shafts
// were at boot: the pendulum hanging), estimates the velocities by filtered differences of the counts,
// and sends u = −K x. K and the state order come from `hilbench lqr` (the plant's own linearisation).
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "control_math/filtered_derivative.hpp"
#include "protocol/packet_codec.hpp"

namespace hilbench {
struct DeviceSpec;
}  // namespace hilbench

namespace hilbench::test {

struct LqrGains {
  std::vector<std::string> states;  // the plant's state names, K's column order
  std::vector<double> K;            // one input
};

// Runs `hilbench lqr --plant PRESET --Q q1,.. --R r [extra...]` and reads its JSON. Throws with the CLI's
// message if it fails.
LqrGains lqr_from_cli(const std::string& preset, const std::vector<double>& Q, double R,
                      const std::vector<std::string>& extra_args);

class FurutaLqrHost {
 public:
  // `boot_pose`: the true shaft angles (by plant output name) when the MCU zeroed its counters.
  // `wrapped_state`: the pendulum angle, reported in (−π, π] so that upright is 0 whichever way round.
  FurutaLqrHost(const std::string& preset, LqrGains gains, const std::map<std::string, double>& boot_pose,
                const std::string& wrapped_state, double derivative_filter_s);

  // Updates the state estimate from one telemetry packet; the rates use the MCU's micros() (`time`)
  // since the previous packet given to measure(), the first packet only primes them.
  void measure(std::span<const std::uint8_t> packet);
  // u = −K x, then the command packet's bytes.
  [[nodiscard]] std::vector<std::uint8_t> command_bytes();
  [[nodiscard]] float last_command() const { return last_command_; }
  [[nodiscard]] const std::vector<double>& state() const { return x_; }
  // Where the telemetry echoes the command's bytes (the field named like the command's).
  [[nodiscard]] std::size_t echo_offset() const { return telemetry_.layout().field(echo_field_).offset; }
  [[nodiscard]] const LqrGains& gains() const { return gains_; }
  [[nodiscard]] std::size_t telemetry_size() const { return telemetry_.size(); }
  [[nodiscard]] const std::string& banner() const { return banner_; }
  [[nodiscard]] long baud() const { return baud_; }

 private:
  // The host's knowledge of the rig: its plant (parameters), protocol and encoders, as its files say.
  FurutaLqrHost(const DeviceSpec& device, LqrGains gains, const std::map<std::string, double>& boot_pose,
                const std::string& wrapped_state, double derivative_filter_s);
  struct Channel {
    std::size_t field = 0;
    double rad_per_count = 0.0, zero_rad = 0.0;
    bool wrap = false;
  };
  struct StateSource {
    std::size_t channel = 0;
    bool derivative = false;
  };
  LqrGains gains_;
  PacketBuffer telemetry_, command_;
  std::string banner_;
  long baud_ = 0;
  std::size_t echo_field_ = 0, time_field_ = 0;
  std::optional<std::uint32_t> last_time_;
  std::vector<Channel> channels_;
  std::vector<double> unwrapped_;
  std::vector<controllers::FilteredDerivative> derivatives_;
  std::vector<StateSource> sources_;
  std::vector<double> x_;
  float last_command_ = 0.0f;
};

}  // namespace hilbench::test
