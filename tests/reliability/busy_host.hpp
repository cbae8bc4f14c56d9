#pragma once
// A host that exchanges on the pty, as fast as the device answers, on a thread of its own until
// stopped: the device's side of a reliability test ("it keeps serving"). Every command must get its
// 24-byte reply with its own value echoed; commands() and replies() count them.
#include <atomic>
#include <chrono>
#include <cstring>
#include <vector>
#include <string>
#include <thread>

#include "support/serial_host.hpp"

namespace hilbench::test {

// A command's four bytes as a host writes them (little-endian float).
inline std::vector<std::uint8_t> float_bytes(float u) {
  std::vector<std::uint8_t> b(4);
  std::memcpy(b.data(), &u, 4);
  return b;
}

class BusyHost {
 public:
  explicit BusyHost(const std::string& link) : port_(link, 250000) {
    open_and_boot(port_);
    thread_ = std::thread([this] {
      float u = 20.0f;
      while (going_) {
        u = u >= 60.0f ? 20.0f : u + 0.5f;
        port_.write_float(u);
        const auto reply = port_.read(24, 10.0);
        ++commands_;
        if (reply.size() == 24 && AeroPacket::decode(reply).control == u) ++replies_;
      }
    });
  }
  ~BusyHost() { stop(); }
  BusyHost(const BusyHost&) = delete;
  BusyHost& operator=(const BusyHost&) = delete;
  void stop() {
    going_ = false;
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] int commands() const { return commands_; }
  [[nodiscard]] int replies() const { return replies_; }

 private:
  SerialHost port_;
  std::atomic<bool> going_{true};
  std::atomic<int> commands_{0}, replies_{0};
  std::thread thread_;
};

// Waits until `done()` or timeout_s passes (a deadline for a liveness check, never a speed test).
template <class Done>
bool eventually(Done done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace hilbench::test
