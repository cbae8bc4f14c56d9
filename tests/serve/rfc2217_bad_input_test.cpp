// `hilbench serve --rfc2217` against hand-written Telnet clients on a real socket: each kind of bad input
// is counted and named on stderr while the device keeps serving, and a clean client afterwards gets
// bit-exact replies.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>
#include <string>
#include <vector>

#include "support/serve_process.hpp"
#include "support/tcp_client.hpp"
#include "transport/telnet_codec.hpp"

namespace hilbench {
namespace {

using test::ServeProcess;
using test::TcpClient;
using Bytes = std::vector<std::uint8_t>;
using namespace telnet;

// Time for the server to see a client's close before the next connects (one client at a time).
constexpr auto kBetweenClients = std::chrono::milliseconds(150);

// The greeting the server sends first: WILL/DO BINARY, WILL/DO SGA, WILL COM-PORT-OPTION.
constexpr std::size_t kGreeting = 15;

Bytes com_port(std::uint8_t code, Bytes value) {
  Bytes body{code};
  body.insert(body.end(), value.begin(), value.end());
  return subnegotiation_frame(kOptComPort, body);
}

Bytes command(float u) {
  Bytes b(4);
  std::memcpy(b.data(), &u, 4);
  return b;
}

// The device's data from the connection (Telnet answers and IAC doubling undone), `n` bytes of it.
std::string read_data(TcpClient& client, std::size_t n) {
  struct Collect final : DecoderSink {
    std::string out;
    void data(std::span<const std::uint8_t> b) override { out.append(b.begin(), b.end()); }
    void negotiation(std::uint8_t, std::uint8_t) override {}
    void subnegotiation(std::span<const std::uint8_t>) override {}
    void command(std::uint8_t) override {}
    void error(const std::string&, std::uint64_t) override {}
  } sink;
  Decoder decoder;
  while (sink.out.size() < n) {
    const std::string chunk = client.receive(1);
    if (chunk.empty()) break;
    decoder.feed(std::span(reinterpret_cast<const std::uint8_t*>(chunk.data()), chunk.size()), sink);
  }
  return sink.out;
}

float echo_of(const std::string& packet) {
  float echo = 0;
  std::memcpy(&echo, packet.data() + 8, 4);
  return echo;
}

TEST(ServeRfc2217, BadTelnetInputIsCountedAndNamedWhileTheDeviceKeepsServing) {
  ServeProcess server({"--rfc2217", "127.0.0.1:0", "--boot-ms", "50", "--no-realtime"});
  ASSERT_EQ(server.link().rfind("rfc2217://127.0.0.1:", 0), 0u) << server.link();
  const int port = test::port_of(server.link());
  {
    // A client that never negotiates and sends raw bytes: taken as data (the device, powered since the
    // start and never reset by DTR, answers the command).
    // Connected after the power-on boot (50 ms), whose banner went to nobody.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    TcpClient raw(port);
    ASSERT_TRUE(raw.connected());
    EXPECT_EQ(raw.receive(kGreeting).size(), kGreeting);
    raw.send(command(7.0f));
    const std::string reply = read_data(raw, 24);
    ASSERT_EQ(reply.size(), 24u);
    EXPECT_EQ(echo_of(reply), 7.0f);
  }
  std::this_thread::sleep_for(kBetweenClients);
  {
    TcpClient bad(port);
    ASSERT_TRUE(bad.connected());
    EXPECT_EQ(bad.receive(kGreeting).size(), kGreeting);
    // An unknown option, split over three writes: refused with DONT.
    bad.send(Bytes{kIac});
    bad.send(Bytes{kWill});
    bad.send(Bytes{99});
    EXPECT_EQ(bad.receive(3), std::string({static_cast<char>(kIac), static_cast<char>(kDont), 99}));
    // DTR raised: the reset, then the banner and the boot packet.
    bad.send(com_port(5, {8}));
    EXPECT_EQ(read_data(bad, 22 + 24).substr(0, 22), "--- MCU starting ---\r\n");
    // A subnegotiation far over the limit, ended only much later: dropped to its SE; the command after it
    // is answered exactly.
    Bytes flood{kIac, kSb, kOptComPort};
    flood.insert(flood.end(), 5000, 0x41);
    flood.insert(flood.end(), {kIac, kSe});
    bad.send(flood);
    bad.send(command(-3.5f));
    std::string reply = read_data(bad, 24);
    ASSERT_EQ(reply.size(), 24u);
    EXPECT_EQ(echo_of(reply), -3.5f);
    // IAC before a non-command byte, then half a command, a lone IAC and the close (mid-packet).
    bad.send(Bytes{kIac, 0x05});
    bad.send(Bytes{0x00, 0x00, kIac});
  }
  std::this_thread::sleep_for(kBetweenClients);
  {
    // A subnegotiation over the limit that is never terminated: the client closes inside it.
    TcpClient unterminated(port);
    ASSERT_TRUE(unterminated.connected());
    EXPECT_EQ(unterminated.receive(kGreeting).size(), kGreeting);
    Bytes open_sb{kIac, kSb, kOptComPort, 1};
    open_sb.insert(open_sb.end(), 1000, 0x42);
    unterminated.send(open_sb);
  }
  std::this_thread::sleep_for(kBetweenClients);
  {
    // A clean client afterwards: commands whose bytes hold 0xFF go doubled and come back exact.
    TcpClient good(port);
    ASSERT_TRUE(good.connected());
    EXPECT_EQ(good.receive(kGreeting).size(), kGreeting);
    good.send(com_port(5, {8}));
    EXPECT_EQ(read_data(good, 22 + 24).substr(0, 22), "--- MCU starting ---\r\n");
    for (const float u : {0.0f, 12.5f, -1.0f}) {
      Bytes c = command(u);
      c[0] = 0xFF;  // a mantissa byte of 0xFF
      float expected = 0;
      std::memcpy(&expected, c.data(), 4);
      Bytes wire;
      escape_into(c, wire);
      good.send(wire);
      const std::string reply = read_data(good, 24);
      ASSERT_EQ(reply.size(), 24u);
      EXPECT_EQ(echo_of(reply), expected);
    }
  }
  ASSERT_EQ(server.stop(), 0);
  const auto t = server.final_stats()["transport"];
  EXPECT_EQ(t["connections"], 4);
  EXPECT_EQ(t["data_before_negotiation"], 4);
  EXPECT_EQ(t["refused_options"], 1);
  EXPECT_EQ(t["oversized_subnegotiation"], 2);
  EXPECT_EQ(t["invalid_iac"], 1);
  EXPECT_EQ(t["truncated_at_close"], 2);
  EXPECT_EQ(t["dtr_resets"], 2);
  const std::string& err = server.errors();
  EXPECT_NE(err.find("--rfc2217 client: the client sends data without any Telnet negotiation"), std::string::npos) << err;
  EXPECT_NE(err.find("refused Telnet option 99 (unknown)"), std::string::npos) << err;
  EXPECT_NE(err.find("subnegotiation longer than 64 bytes; dropped up to its IAC SE (byte"), std::string::npos) << err;
  EXPECT_NE(err.find("IAC followed by 5, which is no Telnet command"), std::string::npos) << err;
  EXPECT_NE(err.find("the connection ended inside an IAC sequence"), std::string::npos) << err;
  EXPECT_NE(err.find("the connection ended inside a subnegotiation"), std::string::npos) << err;
}

}  // namespace
}  // namespace hilbench
