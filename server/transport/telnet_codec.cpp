#include "telnet_codec.hpp"

namespace hilbench::telnet {

void Decoder::flush_data(DecoderSink& sink) {
  if (data_.empty()) return;
  sink.data(data_);
  data_.clear();
}

void Decoder::after_iac(std::uint8_t b, std::uint64_t at, DecoderSink& sink) {
  state_ = State::data;
  if (b == kIac) {
    data_.push_back(kIac);
  } else if (b == kWill || b == kWont || b == kDo || b == kDont) {
    verb_ = b;
    state_ = State::verb;
  } else if (b == kSb) {
    flush_data(sink);
    sb_.clear();
    state_ = State::sb;
  } else if (b == kSe) {
    ++counters_.empty_subnegotiation;
    flush_data(sink);
    sink.error("IAC SE without IAC SB", at);
  } else if (b > kSe) {
    flush_data(sink);
    sink.command(b);
  } else {
    // Not a Telnet command: RFC 854 has none below 240. The IAC is dropped and the byte kept as
    // data, which is what the client most likely meant (an undoubled 0xFF before it).
    ++counters_.invalid_iac;
    flush_data(sink);
    sink.error("IAC followed by " + std::to_string(b) + ", which is no Telnet command", at);
    data_.push_back(b);
  }
}

void Decoder::feed(std::span<const std::uint8_t> bytes, DecoderSink& sink) {
  for (const std::uint8_t b : bytes) {
    const std::uint64_t at = offset_++;
    ++counters_.bytes;
    switch (state_) {
      case State::data:
        if (b == kIac) state_ = State::iac;
        else data_.push_back(b);
        break;
      case State::iac:
        after_iac(b, at, sink);
        break;
      case State::verb:
        flush_data(sink);
        sink.negotiation(verb_, b);
        state_ = State::data;
        break;
      case State::sb:
        if (b == kIac) {
          state_ = State::sb_iac;
        } else if (sb_.size() < max_subnegotiation_) {
          sb_.push_back(b);
        } else {
          ++counters_.oversized_subnegotiation;
          sink.error("subnegotiation longer than " + std::to_string(max_subnegotiation_) + " bytes; dropped up to its IAC SE", at);
          sb_.clear();
          state_ = State::sb_overflow;
        }
        break;
      case State::sb_iac:
        if (b == kIac) {
          if (sb_.size() < max_subnegotiation_) {
            sb_.push_back(kIac);
            state_ = State::sb;
          } else {
            ++counters_.oversized_subnegotiation;
            sink.error("subnegotiation longer than " + std::to_string(max_subnegotiation_) + " bytes; dropped up to its IAC SE", at);
            sb_.clear();
            state_ = State::sb_overflow;
          }
        } else if (b == kSe) {
          state_ = State::data;
          if (sb_.empty()) {
            ++counters_.empty_subnegotiation;
            sink.error("empty subnegotiation", at);
          } else {
            sink.subnegotiation(sb_);
          }
          sb_.clear();
        } else {
          // IAC + command inside SB: RFC 855 allows only IAC IAC and IAC SE there. The SB is ended as if
          // SE had come (a client that forgot its SE gets its command through).
          sink.error("IAC " + std::to_string(b) + " inside a subnegotiation; taken as its end", at);
          if (!sb_.empty()) sink.subnegotiation(sb_);
          else ++counters_.empty_subnegotiation;
          sb_.clear();
          after_iac(b, at, sink);
        }
        break;
      case State::sb_overflow:
        if (b == kIac) state_ = State::sb_overflow_iac;
        break;
      case State::sb_overflow_iac:
        state_ = b == kSe ? State::data : State::sb_overflow;
        break;
    }
  }
  flush_data(sink);
}

void Decoder::end(DecoderSink& sink) {
  flush_data(sink);
  if (state_ != State::data) {
    ++counters_.truncated_at_close;
    sink.error(state_ == State::iac || state_ == State::verb ? "the connection ended inside an IAC sequence"
                                                             : "the connection ended inside a subnegotiation",
               offset_);
  }
  state_ = State::data;
  sb_.clear();
}

void escape_into(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& out) {
  out.reserve(out.size() + data.size());
  for (const std::uint8_t b : data) {
    out.push_back(b);
    if (b == kIac) out.push_back(kIac);
  }
}

std::vector<std::uint8_t> subnegotiation_frame(std::uint8_t option, std::span<const std::uint8_t> body) {
  std::vector<std::uint8_t> out{kIac, kSb, option};
  escape_into(body, out);
  out.push_back(kIac);
  out.push_back(kSe);
  return out;
}

const char* option_name(std::uint8_t option) {
  switch (option) {
    case kOptBinary: return "BINARY";
    case kOptEcho: return "ECHO";
    case kOptSga: return "SUPPRESS-GO-AHEAD";
    case kOptComPort: return "COM-PORT-OPTION";
    default: return "unknown";
  }
}

}  // namespace hilbench::telnet
