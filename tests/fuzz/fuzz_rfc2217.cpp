// Fuzzes the RFC 2217 (Telnet COM-PORT-OPTION) server side, and the Telnet decoder under it: the input is
// everything a client sends on one connection, given to one Rfc2217Server in a single read and to another
// in reads of pseudo-random sizes (seeded by the input's first byte), as the socket may split it.
// Findings besides crashes: the two disagree on the data for the UART, the replies to the client, the
// warnings, a DTR rise, the end of the client's open or the line speed it set (a decoder must not
// depend on where a read ended), and stats that cannot be serialized.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "transport/rfc2217_server.hpp"

namespace {

struct Outcome {
  std::vector<std::uint8_t> data, reply;
  std::vector<std::string> warnings;
  int dtr_rises = 0, ready = 0;
};

void take(const hilbench::Rfc2217Inbound& in, Outcome& o) {
  o.data.insert(o.data.end(), in.data.begin(), in.data.end());
  o.reply.insert(o.reply.end(), in.reply.begin(), in.reply.end());
  o.warnings.insert(o.warnings.end(), in.warnings.begin(), in.warnings.end());
  o.dtr_rises += in.dtr_rose ? 1 : 0;
  o.ready += in.host_ready ? 1 : 0;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilbench;
  if (size == 0) return 0;
  const std::uint8_t split_seed = data[0];
  const auto stream = fuzz::bytes(data + 1, size - 1);
  fuzz::refused_cleanly_or_ran("rfc2217", [&] {
    Rfc2217Server whole(250000, "hilbench aeroshield"), split(250000, "hilbench aeroshield");
    (void)whole.greeting();
    (void)split.greeting();
    Outcome a, b;
    {
      Rfc2217Inbound in;
      whole.receive(stream, in);
      take(in, a);
    }
    std::uint32_t x = 2463534242u ^ split_seed;  // xorshift32: read sizes 1..32
    for (std::size_t at = 0; at < stream.size();) {
      x ^= x << 13, x ^= x >> 17, x ^= x << 5;
      const std::size_t n = std::min<std::size_t>(1 + x % 32, stream.size() - at);
      Rfc2217Inbound in;
      split.receive(stream.subspan(at, n), in);
      take(in, b);
      at += n;
    }
    const auto end_a = whole.disconnected(), end_b = split.disconnected();
    a.warnings.insert(a.warnings.end(), end_a.begin(), end_a.end());
    b.warnings.insert(b.warnings.end(), end_b.begin(), end_b.end());
    if (a.data != b.data) fuzz::finding("rfc2217", "the UART data depends on how the stream was split");
    if (a.reply != b.reply) fuzz::finding("rfc2217", "the replies depend on how the stream was split");
    if (a.warnings != b.warnings) fuzz::finding("rfc2217", "the warnings depend on how the stream was split");
    if ((a.dtr_rises > 0) != (b.dtr_rises > 0) || (a.ready > 0) != (b.ready > 0)) {
      fuzz::finding("rfc2217", "a DTR rise or the end of the open depends on how the stream was split");
    }
    if (whole.host_baud() != split.host_baud()) fuzz::finding("rfc2217", "the line speed depends on how the stream was split");
    (void)whole.stats().dump();
  });
  return 0;
}
