#include "true_state_monitor.hpp"

#include <chrono>
#include <cmath>
#include <exception>

namespace hilbench::test {

TrueStateMonitor::TrueStateMonitor(int control_port, std::string state_name, double period_s)
    : client_(control_port), state_name_(std::move(state_name)) {
  thread_ = std::thread([this, period_s] { run(period_s); });
}

TrueStateMonitor::~TrueStateMonitor() { stop(); }

void TrueStateMonitor::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

void TrueStateMonitor::run(double period_s) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(period_s));
  auto next = start;
  try {
    while (!stopping_) {
      const auto reply = client_.request(R"({"cmd":"state"})");
      const auto& states = reply.at("plant").at("states");
      if (!states.contains(state_name_)) {
        summary_.error = "the plant has no state '" + state_name_ + "': " + states.dump();
        return;
      }
      const double value = states.at(state_name_).get<double>();
      ++summary_.samples;
      summary_.last = value;
      if (!(std::abs(value) <= summary_.max_abs)) {  // NaN counts as the worst
        summary_.max_abs = std::isfinite(value) ? std::abs(value) : INFINITY;
        summary_.max_abs_at_s = std::chrono::duration<double>(clock::now() - start).count();
      }
      // Absolute deadlines; after a late wake-up the next sample is simply taken at once.
      next += period;
      if (next < clock::now()) next = clock::now();
      std::this_thread::sleep_until(next);
    }
  } catch (const std::exception& e) {
    summary_.error = std::string("control channel: ") + e.what();
  }
}

}  // namespace hilbench::test
