#pragma once
// Whatever releases one device's reply bytes to its host at their modelled instants, never earlier:
// a TxScheduler (its own real-time thread, a spin before each deadline: `--pacing precise`, serve's
// default) or one queue of a ReleaseService (one thread for many devices, timer wake-ups batched, no
// spin: `--pacing batched`, the lab's default). The real clock of a serve session owns one.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mcu/uart_lines.hpp"
#include "util/quantiles.hpp"

namespace hilbench {

enum class Pacing { precise, batched };
[[nodiscard]] const char* pacing_name(Pacing pacing);
// "precise" | "batched"; ConfigError "WHERE: expected precise or batched, got 'x'" (WHERE: "--pacing",
// "lab.json: pacing").
[[nodiscard]] Pacing parse_pacing(const std::string& text, const std::string& where);

// A reset at bench time t: erases from `queue` (release order) every byte not released by then, adds
// the packets they would have completed to `lost`, returns how many bytes. Both releasers' drop_after.
inline std::size_t erase_after(std::deque<ScheduledByte>& queue, std::int64_t t_ns, std::vector<std::shared_ptr<PacketRecord>>& lost) {
  const auto first = std::find_if(queue.begin(), queue.end(), [&](const ScheduledByte& b) { return b.release > t_ns; });
  for (auto it = first; it != queue.end(); ++it) {
    if (it->completes) lost.push_back(it->completes);
  }
  const auto n = static_cast<std::size_t>(std::distance(first, queue.end()));
  queue.erase(first, queue.end());
  return n;
}

class ByteReleaser {
 public:
  // write: hands bytes to the transport now, returns how many it accepted.
  // completed: a packet's last byte was handed over at `actual_ns` (bench time) — or dropped.
  using WriteFn = std::function<std::size_t(std::span<const std::uint8_t>)>;
  using CompletedFn = std::function<void(const std::shared_ptr<PacketRecord>&, std::int64_t actual_ns, bool delivered)>;

  virtual ~ByteReleaser() = default;
  virtual void start(bool realtime_priority) = 0;
  virtual void stop() = 0;
  virtual void push(std::vector<ScheduledByte> bytes) = 0;
  // Drops every byte not released by bench time t (a reset); returns how many. On return no byte taken
  // for release before the call is still being written (a batch in the thread's hands is finished
  // first): a host's open can then be sure that nothing queued before it reaches the new host.
  virtual std::size_t drop_after(std::int64_t t_ns) = 0;

  [[nodiscard]] virtual std::uint64_t bytes_refused() const = 0;
  [[nodiscard]] virtual Quantiles lateness_us() const = 0;  // last byte of each packet: written − modelled
  [[nodiscard]] virtual bool realtime_granted() const = 0;
  // Forgets the lateness measured so far (a measurement from now on: after a class has booted).
  virtual void reset_lateness() = 0;
};

}  // namespace hilbench
