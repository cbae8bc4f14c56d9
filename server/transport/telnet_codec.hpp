#pragma once
// The Telnet byte layer (RFC 854/855) that RFC 2217 runs on: a decoder that splits a client's stream into
// data, option negotiations (WILL/WONT/DO/DONT), subnegotiations (IAC SB ... IAC SE) and other commands,
// across any split of the stream into reads; and the IAC doubling of data going the other way. No I/O:
// the transport feeds it what the socket read and sends what it is given.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hilbench::telnet {

inline constexpr std::uint8_t kIac = 255, kDont = 254, kDo = 253, kWont = 252, kWill = 251, kSb = 250, kSe = 240;
inline constexpr std::uint8_t kOptBinary = 0, kOptEcho = 1, kOptSga = 3, kOptComPort = 44;

// What the decoder found, in stream order. Data runs are delivered whole (IAC IAC undone).
class DecoderSink {
 public:
  virtual ~DecoderSink() = default;
  virtual void data(std::span<const std::uint8_t> bytes) = 0;
  virtual void negotiation(std::uint8_t verb, std::uint8_t option) = 0;  // verb: kWill, kWont, kDo, kDont
  // The bytes between IAC SB and IAC SE, IAC IAC undone; the first is the option.
  virtual void subnegotiation(std::span<const std::uint8_t> body) = 0;
  virtual void command(std::uint8_t code) = 0;  // NOP, BRK, AYT, ... (241-249)
  // A protocol error, with the offset in the connection's stream of the byte that showed it.
  virtual void error(const std::string& what, std::uint64_t offset) = 0;
};

struct DecoderCounters {
  std::uint64_t bytes = 0;               // every byte fed
  std::uint64_t invalid_iac = 0;         // IAC followed by a byte that is no Telnet command (< 240)
  std::uint64_t oversized_subnegotiation = 0;  // SB bodies longer than the limit (dropped to their SE)
  std::uint64_t empty_subnegotiation = 0;      // IAC SB IAC SE, or SE without SB
  std::uint64_t truncated_at_close = 0;  // the connection ended inside an IAC sequence or a subnegotiation
};

class Decoder {
 public:
  explicit Decoder(std::size_t max_subnegotiation = 64) : max_subnegotiation_(max_subnegotiation) {}

  void feed(std::span<const std::uint8_t> bytes, DecoderSink& sink);
  // The connection ended: an unfinished sequence is counted and reported, and the state cleared.
  void end(DecoderSink& sink);

  [[nodiscard]] const DecoderCounters& counters() const { return counters_; }

 private:
  enum class State { data, iac, verb, sb, sb_iac, sb_overflow, sb_overflow_iac };
  void flush_data(DecoderSink& sink);
  // The byte after an IAC in data (or after an IAC inside a subnegotiation that ends it).
  void after_iac(std::uint8_t b, std::uint64_t at, DecoderSink& sink);

  std::size_t max_subnegotiation_;
  State state_ = State::data;
  std::uint8_t verb_ = 0;
  std::vector<std::uint8_t> data_;  // the current data run
  std::vector<std::uint8_t> sb_;    // the current subnegotiation body
  std::uint64_t offset_ = 0;        // stream offset of the next byte
  DecoderCounters counters_;
};

// `data` with every 0xFF doubled, appended to `out`.
void escape_into(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& out);

// IAC SB option body... IAC SE, the body escaped.
[[nodiscard]] std::vector<std::uint8_t> subnegotiation_frame(std::uint8_t option, std::span<const std::uint8_t> body);

[[nodiscard]] const char* option_name(std::uint8_t option);

}  // namespace hilbench::telnet
