// The RFC 2217 access-server rules, byte by byte: the options offered and accepted, refusals that cannot
// loop, every COM-PORT request answered with the value applied, DTR as the Uno's reset.
#include <gtest/gtest.h>

#include <vector>

#include "transport/rfc2217_server.hpp"

namespace hilbench {
namespace {

using Bytes = std::vector<std::uint8_t>;
using namespace telnet;

Bytes com_port(std::uint8_t code, Bytes value) {
  Bytes body{code};
  body.insert(body.end(), value.begin(), value.end());
  return subnegotiation_frame(kOptComPort, body);
}

Rfc2217Inbound feed(Rfc2217Server& s, const Bytes& bytes) {
  Rfc2217Inbound in;
  s.receive(bytes, in);
  return in;
}

TEST(Rfc2217Server, OffersBinarySgaAndComPortAndAcceptsTheirAnswersWithoutReplying) {
  Rfc2217Server s(250000, "hilbench aeroshield");
  EXPECT_EQ(s.greeting(), (Bytes{kIac, kWill, kOptBinary, kIac, kDo, kOptBinary, kIac, kWill, kOptSga, kIac, kDo, kOptSga,
                                 kIac, kWill, kOptComPort}));
  // The answers to our offers (what pyserial sends back) need no reply; a second DO for an enabled option neither.
  const auto in = feed(s, {kIac, kDo, kOptBinary, kIac, kWill, kOptBinary, kIac, kDo, kOptSga, kIac, kWill, kOptSga,
                           kIac, kDo, kOptComPort, kIac, kDo, kOptComPort});
  EXPECT_TRUE(in.reply.empty());
  EXPECT_TRUE(in.warnings.empty());
}

TEST(Rfc2217Server, AcceptsTheClientsComPortOfferAndRefusesEchoAndUnknownOptionsOnce) {
  Rfc2217Server s(250000, "x");
  (void)s.greeting();
  auto in = feed(s, {kIac, kWill, kOptComPort, kIac, kDo, kOptEcho, kIac, kWill, 99});
  EXPECT_EQ(in.reply, (Bytes{kIac, kDo, kOptComPort, kIac, kWont, kOptEcho, kIac, kDont, 99}));
  EXPECT_EQ(in.warnings.size(), 2u);
  // A refusal of something already off is not answered (RFC 1143: no loops).
  in = feed(s, {kIac, kWont, 99, kIac, kDont, kOptEcho});
  EXPECT_TRUE(in.reply.empty());
  EXPECT_EQ(s.stats()["refused_options"], 2);
}

TEST(Rfc2217Server, TheBaudRateIsTheHostsUntilSetAndEveryRequestIsAnsweredWithTheValueApplied) {
  Rfc2217Server s(250000, "x");
  (void)s.greeting();
  EXPECT_FALSE(s.host_baud());
  auto in = feed(s, com_port(1, {0, 0, 0, 0}));  // a request for the current speed
  EXPECT_EQ(in.reply, com_port(101, {0x00, 0x03, 0xD0, 0x90}));  // 250000
  in = feed(s, com_port(1, {0x00, 0x01, 0xC2, 0x00}));  // 115200
  EXPECT_EQ(in.reply, com_port(101, {0x00, 0x01, 0xC2, 0x00}));
  EXPECT_EQ(s.host_baud(), 115200);
  // A speed whose bytes contain 0xFF travels doubled and is read back exactly.
  in = feed(s, com_port(1, {0x00, 0x00, 0xFF, 0xFF}));
  EXPECT_EQ(s.host_baud(), 65535);
  EXPECT_EQ(in.reply, com_port(101, {0x00, 0x00, 0xFF, 0xFF}));
}

TEST(Rfc2217Server, OnlyEightNOneIsAppliedAndAnotherFramingIsRefusedByTheAnswer) {
  Rfc2217Server s(250000, "x");
  (void)s.greeting();
  EXPECT_EQ(feed(s, com_port(2, {8})).reply, com_port(102, {8}));
  EXPECT_EQ(feed(s, com_port(3, {1})).reply, com_port(103, {1}));
  EXPECT_EQ(feed(s, com_port(4, {1})).reply, com_port(104, {1}));
  auto in = feed(s, com_port(2, {7}));
  EXPECT_EQ(in.reply, com_port(102, {8}));
  ASSERT_EQ(in.warnings.size(), 1u);
  EXPECT_EQ(in.warnings[0], "refused data size 7: only 8N1 is emulated");
  EXPECT_EQ(feed(s, com_port(3, {3})).reply, com_port(103, {1}));  // EVEN -> NONE
  EXPECT_EQ(feed(s, com_port(4, {2})).reply, com_port(104, {1}));  // two stop bits -> one
  EXPECT_EQ(feed(s, com_port(5, {3})).reply, com_port(105, {1}));  // hardware flow -> none
  EXPECT_EQ(s.stats()["refused_settings"], 4);
}

TEST(Rfc2217Server, DtrRaisedAfterBeingLowResetsAndTheTransmitPurgeAfterItEndsTheOpen) {
  Rfc2217Server s(250000, "x");
  (void)s.greeting();
  auto in = feed(s, com_port(5, {7}));
  EXPECT_EQ(in.reply, com_port(105, {9}));  // DTR is low before the client raises it
  in = feed(s, com_port(5, {8}));
  EXPECT_TRUE(in.dtr_rose);
  EXPECT_EQ(in.reply, com_port(105, {8}));
  EXPECT_FALSE(feed(s, com_port(5, {8})).dtr_rose);  // already high: no edge
  in = feed(s, com_port(5, {11}));
  EXPECT_EQ(in.reply, com_port(105, {11}));
  // pyserial's open ends: purge the receive side (it then empties its own queue), then the transmit side.
  in = feed(s, com_port(12, {1}));
  EXPECT_FALSE(in.host_ready);
  EXPECT_EQ(in.reply, com_port(112, {1}));
  in = feed(s, com_port(12, {2}));
  EXPECT_TRUE(in.host_ready);
  EXPECT_EQ(in.reply, com_port(112, {2}));
  EXPECT_FALSE(feed(s, com_port(12, {2})).host_ready);  // only the first after the edge
  EXPECT_FALSE(feed(s, com_port(5, {9})).dtr_rose);
  EXPECT_TRUE(feed(s, com_port(5, {8})).dtr_rose);  // low, then high again: another reset
  EXPECT_EQ(s.stats()["dtr_resets"], 2);
  EXPECT_TRUE(s.disconnected().empty());
  EXPECT_FALSE(s.dtr());
}

TEST(Rfc2217Server, SignatureMasksModemAndLineStateAndFlowSuspend) {
  Rfc2217Server s(250000, "hilbench aeroshield");
  (void)s.greeting();
  EXPECT_EQ(feed(s, com_port(0, {})).reply, com_port(100, Bytes{'h', 'i', 'l', 'b', 'e', 'n', 'c', 'h', ' ', 'a', 'e',
                                                                 'r', 'o', 's', 'h', 'i', 'e', 'l', 'd'}));
  EXPECT_TRUE(feed(s, com_port(0, {'p', 'y'})).reply.empty());  // the client's own signature needs no answer
  EXPECT_EQ(feed(s, com_port(6, {})).reply, com_port(106, {0x00}));  // line-state mask 0 by default
  EXPECT_EQ(feed(s, com_port(10, {0xFF})).reply, com_port(110, {0xFF}));
  EXPECT_EQ(feed(s, com_port(6, {})).reply, com_port(106, {0x60}));
  EXPECT_EQ(feed(s, com_port(11, {0x30})).reply, com_port(111, {0x30}));
  EXPECT_EQ(feed(s, com_port(7, {})).reply, com_port(107, {0x00}));
  EXPECT_FALSE(s.suspended());
  (void)feed(s, com_port(8, {}));
  EXPECT_TRUE(s.suspended());
  (void)feed(s, com_port(9, {}));
  EXPECT_FALSE(s.suspended());
}

TEST(Rfc2217Server, MalformedAndUnknownRequestsAreCountedNamedAndTheDataAroundThemKept) {
  Rfc2217Server s(250000, "x");
  (void)s.greeting();
  Bytes stream = {'a'};
  for (const Bytes& bad : {com_port(1, {1, 2}), com_port(12, {9}), com_port(77, {1}), subnegotiation_frame(24, Bytes{1})}) {
    stream.insert(stream.end(), bad.begin(), bad.end());
  }
  stream.push_back('b');
  const auto in = feed(s, stream);
  EXPECT_EQ(in.data, (Bytes{'a', 'b'}));
  EXPECT_TRUE(in.reply.empty());
  ASSERT_EQ(in.warnings.size(), 5u);  // the first: data before any negotiation
  EXPECT_EQ(in.warnings[1], "malformed COM-PORT-OPTION SET-BAUDRATE (2 value bytes)");
  EXPECT_EQ(in.warnings[2], "malformed COM-PORT-OPTION PURGE-DATA (1 value bytes)");
  EXPECT_EQ(in.warnings[3], "unknown COM-PORT-OPTION command 77; ignored");
  EXPECT_EQ(in.warnings[4], "ignored a subnegotiation of Telnet option 24");
  const auto stats = s.stats();
  EXPECT_EQ(stats["malformed_com_port"], 2);
  EXPECT_EQ(stats["unknown_com_port"], 1);
  EXPECT_EQ(stats["ignored_subnegotiations"], 1);
  EXPECT_EQ(stats["data_before_negotiation"], 1);  // 'a'; 'b' came after the client spoke Telnet
}

TEST(Rfc2217Server, EachConnectionStartsAfreshAndTheCountersAddUp) {
  Rfc2217Server s(250000, "x");
  (void)s.greeting();
  (void)feed(s, com_port(1, {0x00, 0x01, 0xC2, 0x00}));
  (void)feed(s, com_port(5, {8}));
  (void)feed(s, {kIac, kSb, kOptComPort});  // cut off by the close
  const auto last = s.disconnected();
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0], "the connection ended inside a subnegotiation (byte 20 of the connection)");
  (void)s.greeting();
  EXPECT_FALSE(s.host_baud());
  EXPECT_FALSE(s.dtr());
  EXPECT_TRUE(feed(s, com_port(5, {8})).dtr_rose);
  const auto stats = s.stats();
  EXPECT_EQ(stats["connections"], 2);
  EXPECT_EQ(stats["truncated_at_close"], 1);
  EXPECT_EQ(stats["dtr_resets"], 2);
}

}  // namespace
}  // namespace hilbench
