#include "rfc2217_server.hpp"

namespace hilbench {

namespace {

using namespace telnet;

// COM-PORT-OPTION commands, client to server; the server answers with the same code + 100 (RFC 2217).
enum ComPort : std::uint8_t {
  kSignature = 0, kSetBaudrate = 1, kSetDatasize = 2, kSetParity = 3, kSetStopsize = 4, kSetControl = 5,
  kNotifyLinestate = 6, kNotifyModemstate = 7, kFlowSuspend = 8, kFlowResume = 9, kSetLinestateMask = 10,
  kSetModemstateMask = 11, kPurgeData = 12,
};
constexpr std::uint8_t kServerOffset = 100;

// SET-CONTROL values.
enum Control : std::uint8_t {
  kFlowRequest = 0, kFlowNone = 1, kFlowXonXoff = 2, kFlowHardware = 3, kBreakRequest = 4, kBreakOn = 5,
  kBreakOff = 6, kDtrRequest = 7, kDtrOn = 8, kDtrOff = 9, kRtsRequest = 10, kRtsOn = 11, kRtsOff = 12,
  kInboundFlowRequest = 13, kInboundFlowNone = 14, kInboundFlowLast = 19,
};

// The UART's line state when idle: transmit holding register and shift register empty.
constexpr std::uint8_t kLinestateIdle = 0x60;
// The modem lines the device drives towards the host: none (an Uno's USB bridge leaves CTS, DSR, RI and
// CD unasserted).
constexpr std::uint8_t kModemstate = 0x00;

}  // namespace

Rfc2217Server::Rfc2217Server(long device_baud, std::string signature, std::size_t max_subnegotiation)
    : device_baud_(device_baud),
      signature_(std::move(signature)),
      max_subnegotiation_(max_subnegotiation),
      decoder_(max_subnegotiation) {}

bool Rfc2217Server::supported(std::uint8_t option) {
  return option == kOptBinary || option == kOptSga || option == kOptComPort;
}

void Rfc2217Server::reset_connection_state() {
  for (auto& o : ours_) o = {};
  for (auto& o : theirs_) o = {};
  host_baud_.reset();
  dtr_ = rts_ = suspended_ = dtr_raised_since_purge_ = false;
  linestate_mask_ = 0;
  modemstate_mask_ = 255;
  client_signature_.clear();
  negotiated_ = raw_warned_ = false;
  const DecoderCounters& d = decoder_.counters();
  totals_.bytes += d.bytes;
  totals_.invalid_iac += d.invalid_iac;
  totals_.oversized_subnegotiation += d.oversized_subnegotiation;
  totals_.empty_subnegotiation += d.empty_subnegotiation;
  totals_.truncated_at_close += d.truncated_at_close;
  decoder_ = Decoder(max_subnegotiation_);
}

std::vector<std::uint8_t> Rfc2217Server::greeting() {
  reset_connection_state();
  ++counters_.connections;
  std::vector<std::uint8_t> out;
  const auto offer = [&](std::uint8_t verb, std::uint8_t option) {
    out.insert(out.end(), {kIac, verb, option});
    (verb == kWill ? ours_ : theirs_)[option].requested = true;
  };
  offer(kWill, kOptBinary);
  offer(kDo, kOptBinary);
  offer(kWill, kOptSga);
  offer(kDo, kOptSga);
  offer(kWill, kOptComPort);
  return out;
}

void Rfc2217Server::receive(std::span<const std::uint8_t> bytes, Rfc2217Inbound& out) {
  out_ = &out;
  decoder_.feed(bytes, *this);
  out_ = nullptr;
}

std::vector<std::string> Rfc2217Server::disconnected() {
  Rfc2217Inbound last;
  out_ = &last;
  decoder_.end(*this);
  out_ = nullptr;
  dtr_ = false;
  return std::move(last.warnings);
}

void Rfc2217Server::data(std::span<const std::uint8_t> bytes) {
  counters_.data_bytes += bytes.size();
  if (!negotiated_) {
    if (!raw_warned_) {
      raw_warned_ = true;
      out_->warnings.push_back("the client sends data without any Telnet negotiation (a raw TCP client? --tcp serves "
                               "those): taken as data; its 0xFF bytes are read as Telnet commands");
    }
    counters_.data_before_negotiation += bytes.size();
  }
  out_->data.insert(out_->data.end(), bytes.begin(), bytes.end());
}

void Rfc2217Server::send_option(std::uint8_t verb, std::uint8_t option) {
  out_->reply.insert(out_->reply.end(), {kIac, verb, option});
}

void Rfc2217Server::negotiation(std::uint8_t verb, std::uint8_t option) {
  ++counters_.negotiations;
  negotiated_ = true;
  // WILL/WONT speak of the client's side of the option (answered DO/DONT), DO/DONT of ours (WILL/WONT).
  const bool about_theirs = verb == kWill || verb == kWont;
  const bool enable = verb == kWill || verb == kDo;
  OptionSide& side = (about_theirs ? theirs_ : ours_)[option];
  const std::uint8_t yes = about_theirs ? kDo : kWill, no = about_theirs ? kDont : kWont;
  if (enable) {
    if (!supported(option)) {
      ++counters_.refused_options;
      send_option(no, option);
      out_->warnings.push_back(std::string("refused Telnet option ") + std::to_string(option) + " (" +
                               option_name(option) + ")");
      return;
    }
    if (side.requested) {
      side.requested = false;  // the answer to our offer
      side.enabled = true;
    } else if (!side.enabled) {
      side.enabled = true;
      send_option(yes, option);
    }
  } else {
    if (side.requested) {
      side.requested = false;  // our offer refused
    } else if (side.enabled) {
      side.enabled = false;
      send_option(no, option);
    }
  }
}

void Rfc2217Server::command(std::uint8_t) {
  ++counters_.telnet_commands;
  negotiated_ = true;
}

void Rfc2217Server::error(const std::string& what, std::uint64_t offset) {
  out_->warnings.push_back(what + " (byte " + std::to_string(offset) + " of the connection)");
}

void Rfc2217Server::subnegotiation(std::span<const std::uint8_t> body) {
  negotiated_ = true;
  if (body.front() != kOptComPort) {
    ++counters_.ignored_subnegotiations;
    out_->warnings.push_back("ignored a subnegotiation of Telnet option " + std::to_string(body.front()));
    return;
  }
  if (body.size() < 2) {
    ++counters_.malformed_com_port;
    out_->warnings.push_back("COM-PORT-OPTION subnegotiation without a command");
    return;
  }
  ++counters_.com_port_requests;
  com_port(body[1], body.subspan(2));
}

void Rfc2217Server::answer(std::uint8_t code, std::span<const std::uint8_t> value) {
  std::vector<std::uint8_t> body{static_cast<std::uint8_t>(code + kServerOffset)};
  body.insert(body.end(), value.begin(), value.end());
  const auto frame = subnegotiation_frame(kOptComPort, body);
  out_->reply.insert(out_->reply.end(), frame.begin(), frame.end());
}

void Rfc2217Server::com_port(std::uint8_t code, std::span<const std::uint8_t> value) {
  const auto malformed = [&](const char* what) {
    ++counters_.malformed_com_port;
    out_->warnings.push_back(std::string("malformed COM-PORT-OPTION ") + what + " (" + std::to_string(value.size()) +
                             " value bytes)");
  };
  // A framing other than 8N1 cannot be emulated: answered with what stays applied.
  const auto only = [&](std::uint8_t applied, std::uint8_t requested, const char* what) {
    if (requested != 0 && requested != applied) {
      ++counters_.refused_settings;
      out_->warnings.push_back(std::string("refused ") + what + " " + std::to_string(requested) +
                               ": only 8N1 is emulated");
    }
    answer(code, applied);
  };
  switch (code) {
    case kSignature:
      if (value.empty()) {
        answer(code, std::span(reinterpret_cast<const std::uint8_t*>(signature_.data()), signature_.size()));
      } else {
        client_signature_.assign(value.begin(), value.end());
      }
      return;
    case kSetBaudrate: {
      if (value.size() != 4) return malformed("SET-BAUDRATE");
      const std::uint32_t v = (std::uint32_t{value[0]} << 24) | (std::uint32_t{value[1]} << 16) |
                              (std::uint32_t{value[2]} << 8) | std::uint32_t{value[3]};
      if (v != 0) host_baud_ = static_cast<long>(v);
      const auto applied = static_cast<std::uint32_t>(host_baud_.value_or(device_baud_));
      const std::uint8_t bytes[4] = {static_cast<std::uint8_t>(applied >> 24), static_cast<std::uint8_t>(applied >> 16),
                                     static_cast<std::uint8_t>(applied >> 8), static_cast<std::uint8_t>(applied)};
      answer(code, bytes);
      return;
    }
    case kSetDatasize:
      if (value.size() != 1) return malformed("SET-DATASIZE");
      return only(8, value[0], "data size");
    case kSetParity:
      if (value.size() != 1) return malformed("SET-PARITY");
      return only(1, value[0], "parity");  // 1 = NONE
    case kSetStopsize:
      if (value.size() != 1) return malformed("SET-STOPSIZE");
      return only(1, value[0], "stop size");  // 1 = one stop bit
    case kSetControl:
      if (value.size() != 1) return malformed("SET-CONTROL");
      return set_control(value[0]);
    case kNotifyLinestate:
      return answer(code, kLinestateIdle & linestate_mask_);
    case kNotifyModemstate:
      return answer(code, kModemstate & modemstate_mask_);
    case kFlowSuspend:
      suspended_ = true;
      return;
    case kFlowResume:
      suspended_ = false;
      return;
    case kSetLinestateMask:
      if (value.size() != 1) return malformed("SET-LINESTATE-MASK");
      linestate_mask_ = value[0];
      return answer(code, linestate_mask_);
    case kSetModemstateMask:
      if (value.size() != 1) return malformed("SET-MODEMSTATE-MASK");
      modemstate_mask_ = value[0];
      return answer(code, modemstate_mask_);
    case kPurgeData:
      if (value.size() != 1 || value[0] < 1 || value[0] > 3) return malformed("PURGE-DATA");
      ++counters_.purges;
      // pyserial's open() raises DTR, purges the receive side (1) and then empties its own input queue,
      // and ends by purging the transmit side (2): what the device sends after that is what the host reads.
      if (dtr_raised_since_purge_ && (value[0] == 2 || value[0] == 3)) {
        dtr_raised_since_purge_ = false;
        out_->host_ready = true;
      }
      return answer(code, value[0]);
    default:
      ++counters_.unknown_com_port;
      out_->warnings.push_back("unknown COM-PORT-OPTION command " + std::to_string(code) + "; ignored");
      return;
  }
}

void Rfc2217Server::set_control(std::uint8_t v) {
  const auto refuse = [&](std::uint8_t applied, const char* what) {
    ++counters_.refused_settings;
    out_->warnings.push_back(std::string("refused SET-CONTROL ") + std::to_string(v) + " (" + what + ")");
    answer(kSetControl, applied);
  };
  switch (v) {
    case kFlowRequest:
    case kFlowNone: return answer(kSetControl, kFlowNone);
    case kFlowXonXoff:
    case kFlowHardware: return refuse(kFlowNone, "flow control: the device's UART has none");
    case kBreakRequest:
    case kBreakOff: return answer(kSetControl, kBreakOff);
    case kBreakOn: return refuse(kBreakOff, "BREAK is not emulated");
    case kDtrRequest: return answer(kSetControl, dtr_ ? kDtrOn : kDtrOff);
    case kDtrOn:
      if (!dtr_) {
        // Asserted after being low: the USB bridge's DTR pulse, which the Uno's auto-reset turns into a reset.
        dtr_ = true;
        dtr_raised_since_purge_ = true;
        ++counters_.dtr_resets;
        out_->dtr_rose = true;
      }
      return answer(kSetControl, kDtrOn);
    case kDtrOff:
      dtr_ = false;
      return answer(kSetControl, kDtrOff);
    case kRtsRequest: return answer(kSetControl, rts_ ? kRtsOn : kRtsOff);
    case kRtsOn:
      rts_ = true;
      return answer(kSetControl, kRtsOn);
    case kRtsOff:
      rts_ = false;
      return answer(kSetControl, kRtsOff);
    case kInboundFlowRequest:
    case kInboundFlowNone: return answer(kSetControl, kInboundFlowNone);
    default:
      if (v > kInboundFlowNone && v <= kInboundFlowLast) return refuse(kInboundFlowNone, "inbound flow control");
      ++counters_.unknown_com_port;
      out_->warnings.push_back("unknown SET-CONTROL value " + std::to_string(v) + "; ignored");
      return;
  }
}

nlohmann::json Rfc2217Server::stats() const {
  const DecoderCounters& d = decoder_.counters();
  return {{"connections", counters_.connections},
          {"data_bytes", counters_.data_bytes},
          {"negotiations", counters_.negotiations},
          {"refused_options", counters_.refused_options},
          {"com_port_requests", counters_.com_port_requests},
          {"refused_settings", counters_.refused_settings},
          {"unknown_com_port", counters_.unknown_com_port},
          {"malformed_com_port", counters_.malformed_com_port},
          {"ignored_subnegotiations", counters_.ignored_subnegotiations},
          {"dtr_resets", counters_.dtr_resets},
          {"purges", counters_.purges},
          {"telnet_commands", counters_.telnet_commands},
          {"data_before_negotiation", counters_.data_before_negotiation},
          {"invalid_iac", totals_.invalid_iac + d.invalid_iac},
          {"oversized_subnegotiation", totals_.oversized_subnegotiation + d.oversized_subnegotiation},
          {"empty_subnegotiation", totals_.empty_subnegotiation + d.empty_subnegotiation},
          {"truncated_at_close", totals_.truncated_at_close + d.truncated_at_close},
          {"host_baud", host_baud_ ? nlohmann::json(*host_baud_) : nlohmann::json(nullptr)},
          {"dtr", dtr_},
          {"rts", rts_}};
}

}  // namespace hilbench
