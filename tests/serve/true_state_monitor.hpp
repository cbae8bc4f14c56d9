#pragma once
// Watches one true plant state through the serve control channel from its own thread and connection,
// so the assertions of a closed-loop test are on the physics, not on what the host believes, and the
// host loop's timing is not disturbed by the JSON round trips.
#include <atomic>
#include <string>
#include <thread>

#include "support/control_client.hpp"

namespace hilbench::test {

class TrueStateMonitor {
 public:
  // Polls {"cmd":"state"} every period_s and reads plant.states[state_name].
  TrueStateMonitor(int control_port, std::string state_name, double period_s);
  ~TrueStateMonitor();  // stops and joins the thread
  TrueStateMonitor(const TrueStateMonitor&) = delete;
  TrueStateMonitor& operator=(const TrueStateMonitor&) = delete;

  void stop();
  struct Summary {
    int samples = 0;
    double max_abs = 0.0;        // over every sample
    double max_abs_at_s = 0.0;   // seconds after the monitor started
    double last = 0.0;
    std::string error;           // a failed request or a missing state ends the watch and says so here
  };
  // Valid after stop().
  [[nodiscard]] const Summary& summary() const { return summary_; }

 private:
  void run(double period_s);
  ControlClient client_;
  std::string state_name_;
  std::atomic<bool> stopping_{false};
  Summary summary_;
  std::thread thread_;
};

}  // namespace hilbench::test
