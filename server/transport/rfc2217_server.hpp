#pragma once
// The access-server side of RFC 2217 (Telnet COM-PORT-OPTION) for one connection, as a USB-serial adapter
// in front of the emulated MCU would behave: no I/O, so every rule is testable byte by byte.
//
// Telnet options (RFC 854/1143): BINARY both ways, SUPPRESS-GO-AHEAD both ways and COM-PORT-OPTION are
// accepted (and BINARY, SGA and COM-PORT-OPTION offered at connect); every other WILL/DO is refused with
// DONT/WONT, and a negotiation only ever answered when it changes an option's state, so two sides cannot
// loop. COM-PORT-OPTION requests are each answered with the value actually applied:
//   SET-BAUDRATE          the host's line speed (a speed unlike the device's garbles both ways, as on a pty;
//                         `--baud auto` follows it); 0 asks for the current one
//   SET-DATASIZE/PARITY/STOPSIZE  only 8N1 is emulated: another framing is refused by answering 8, NONE,
//                         1 (pyserial then raises "remote rejected value"), counted
//   SET-CONTROL           DTR on after off is the Uno's auto-reset; RTS is kept and reported; flow control
//                         other than none, and BREAK, are refused (answered none / off)
//   PURGE-DATA            answered; nothing to purge (a byte is written to the socket when the modelled
//                         wire delivers it, and a host's byte goes to the UART when it is read)
//   FLOWCONTROL-SUSPEND/RESUME  the device's output to the client stops / resumes (refused bytes counted
//                         by the session like a host that does not read)
//   NOTIFY-LINESTATE/MODEMSTATE, SET-LINESTATE-MASK/MODEMSTATE-MASK, SIGNATURE as the RFC says.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "telnet_codec.hpp"

namespace hilbench {

// What one read from the client amounts to.
struct Rfc2217Inbound {
  std::vector<std::uint8_t> data;   // for the device's UART, Telnet removed
  std::vector<std::uint8_t> reply;  // to send to the client (negotiation and COM-PORT answers)
  bool dtr_rose = false;            // DTR asserted after being low: the MCU resets
  bool host_ready = false;          // the client purged its transmit side after raising DTR: its open is done
  std::vector<std::string> warnings;  // protocol errors and refusals, each naming what and where
};

class Rfc2217Server final : private telnet::DecoderSink {
 public:
  // device_baud answers a speed request before the client has set one; signature is what SIGNATURE returns.
  Rfc2217Server(long device_baud, std::string signature, std::size_t max_subnegotiation = 64);

  // The options the server offers as soon as a client connects.
  [[nodiscard]] std::vector<std::uint8_t> greeting();
  void receive(std::span<const std::uint8_t> bytes, Rfc2217Inbound& out);
  // The connection closed: counts an unfinished sequence (returned as a warning), and the next client
  // starts afresh.
  [[nodiscard]] std::vector<std::string> disconnected();

  // The speed the client set (nullopt until it sets one: a client that never does is taken at the device's).
  [[nodiscard]] std::optional<long> host_baud() const { return host_baud_; }
  [[nodiscard]] bool dtr() const { return dtr_; }
  [[nodiscard]] bool suspended() const { return suspended_; }
  [[nodiscard]] nlohmann::json stats() const;

 private:
  void data(std::span<const std::uint8_t> bytes) override;
  void negotiation(std::uint8_t verb, std::uint8_t option) override;
  void subnegotiation(std::span<const std::uint8_t> body) override;
  void command(std::uint8_t code) override;
  void error(const std::string& what, std::uint64_t offset) override;

  void com_port(std::uint8_t code, std::span<const std::uint8_t> value);
  void set_control(std::uint8_t value);
  void answer(std::uint8_t code, std::span<const std::uint8_t> value);
  void answer(std::uint8_t code, std::uint8_t value) { answer(code, std::span<const std::uint8_t>(&value, 1)); }
  void send_option(std::uint8_t verb, std::uint8_t option);
  void reset_connection_state();

  // One side of one option (RFC 1143 without the queue bits: we never ask twice).
  struct OptionSide {
    bool enabled = false;
    bool requested = false;  // we sent WILL (ours) or DO (theirs) and await the answer
  };
  static bool supported(std::uint8_t option);

  long device_baud_;
  std::string signature_;
  std::size_t max_subnegotiation_;
  telnet::Decoder decoder_;               // one per connection
  telnet::DecoderCounters totals_;        // of the connections before this one
  Rfc2217Inbound* out_ = nullptr;  // the read being processed

  OptionSide ours_[256], theirs_[256];
  std::optional<long> host_baud_;
  bool dtr_ = false, rts_ = false, suspended_ = false;
  bool dtr_raised_since_purge_ = false;
  bool negotiated_ = false;  // this connection has spoken Telnet (a negotiation, subnegotiation or command)
  bool raw_warned_ = false;
  std::uint8_t linestate_mask_ = 0, modemstate_mask_ = 255;
  std::string client_signature_;

  struct Counters {
    std::uint64_t connections = 0, data_bytes = 0, negotiations = 0, refused_options = 0, com_port_requests = 0,
                  refused_settings = 0, unknown_com_port = 0, malformed_com_port = 0, ignored_subnegotiations = 0,
                  dtr_resets = 0, purges = 0, telnet_commands = 0, data_before_negotiation = 0;
  } counters_;
  std::string last_error_;
};

}  // namespace hilbench
