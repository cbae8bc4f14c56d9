#include "host_line.hpp"

#include <iostream>

#include "mcu/uart_baud_mismatch.hpp"

namespace hilbench {

void HostLine::observe(std::optional<long> host) {
  if (!host || *host <= 0) return;
  if (follow_host_) {
    engine_.set_baud(*host);
    return;
  }
  // Only noted here; the warning waits for bytes to actually cross at the wrong speed, because a host
  // that has just opened the port has not yet set its speed (a fresh pty says 38400).
  mismatch_ = *host != engine_.baud() ? std::optional<long>(*host) : std::nullopt;
}

void HostLine::count_garbled(std::size_t bytes) {
  garbled_ += bytes;
  if (warned_) return;
  warned_ = true;
  std::cerr << "hilbench serve: warning: the host set " << *mismatch_ << " baud but the device runs at " << engine_.baud()
            << "; both sides read garbage, as real UARTs would (use --baud auto to follow the host)" << std::endl;
}

std::vector<std::uint8_t> HostLine::inbound(std::span<const std::uint8_t> sent) {
  if (!mismatch_) return {sent.begin(), sent.end()};
  // The host's bytes leave back to back; the device's UART samples them at its own speed.
  std::vector<std::uint8_t> decoded;
  for (const DecodedByte& d : decode_at_other_baud(sent, *mismatch_, engine_.baud())) decoded.push_back(d.value);
  count_garbled(sent.size());
  return decoded;
}

// Each back-to-back run is decoded as one burst, at the host's sampling times; a packet's record completes
// with the decoded byte that ends at or after its real last byte.
void HostLine::outbound(std::vector<ScheduledByte>& bytes) {
  if (!mismatch_) return;
  const BenchNs byte_ns = byte_time_ns(engine_.baud());
  std::vector<ScheduledByte> out;
  std::size_t first = 0;
  while (first < bytes.size()) {
    std::size_t end = first + 1;
    while (end < bytes.size() && bytes[end].release - bytes[end - 1].release <= byte_ns + byte_ns / 4) ++end;
    std::vector<std::uint8_t> run;
    for (std::size_t i = first; i < end; ++i) run.push_back(bytes[i].value);
    const BenchNs start = bytes[first].release - byte_ns;
    const std::size_t run_begin = out.size();
    for (const DecodedByte& d : decode_at_other_baud(run, *mismatch_, engine_.baud())) {
      out.push_back(ScheduledByte{d.value, start + d.done, nullptr, false});
    }
    for (std::size_t i = first; i < end; ++i) {
      if (!bytes[i].completes) continue;
      std::size_t k = run_begin;
      while (k + 1 < out.size() && out[k].release < bytes[i].release) ++k;
      if (k < out.size()) {
        out[k].completes = bytes[i].completes;
      } else {  // nothing decodable (cannot happen for 8N1 bytes, which always start with a falling edge)
        out.push_back(ScheduledByte{0, bytes[i].release, bytes[i].completes, true});
      }
    }
    count_garbled(end - first);
    first = end;
  }
  bytes = std::move(out);
}

}  // namespace hilbench
