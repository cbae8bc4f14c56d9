// The Telnet byte layer: every split of a stream decodes the same, 0xFF round-trips, and each kind of bad
// input is reported with its byte offset and counted without losing the data around it.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "transport/telnet_codec.hpp"

namespace hilbench::telnet {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Records everything the decoder reports, as text, in order.
struct Recorder final : DecoderSink {
  Bytes payload;
  std::vector<std::string> events;
  void data(std::span<const std::uint8_t> bytes) override { payload.insert(payload.end(), bytes.begin(), bytes.end()); }
  void negotiation(std::uint8_t verb, std::uint8_t option) override {
    events.push_back("neg " + std::to_string(verb) + " " + std::to_string(option) + " after " + std::to_string(payload.size()));
  }
  void subnegotiation(std::span<const std::uint8_t> body) override {
    std::string s = "sb";
    for (auto b : body) s += " " + std::to_string(b);
    events.push_back(s);
  }
  void command(std::uint8_t code) override { events.push_back("cmd " + std::to_string(code)); }
  void error(const std::string& what, std::uint64_t offset) override {
    events.push_back("error at " + std::to_string(offset) + ": " + what);
  }
};

TEST(TelnetCodec, DataWithDoubledIacsNegotiationsAndSubnegotiationsDecodeTheSameAtEverySplit) {
  const Bytes stream = {'a', kIac, kIac, 'b', kIac, kWill, kOptBinary, 'c', kIac, kSb, kOptComPort, 1, 0, 3,
                        kIac, kIac, 0, kIac, kSe, kIac, 241, 'd', kIac, kIac};
  Recorder whole;
  Decoder d1;
  d1.feed(stream, whole);
  EXPECT_EQ(whole.payload, (Bytes{'a', kIac, 'b', 'c', 'd', kIac}));
  ASSERT_EQ(whole.events.size(), 3u);
  EXPECT_EQ(whole.events[0], "neg 251 0 after 3");
  EXPECT_EQ(whole.events[1], "sb 44 1 0 3 255 0");
  EXPECT_EQ(whole.events[2], "cmd 241");
  for (std::size_t cut1 = 0; cut1 <= stream.size(); ++cut1) {
    for (std::size_t cut2 = cut1; cut2 <= stream.size(); ++cut2) {
      Recorder r;
      Decoder d;
      d.feed(std::span(stream).subspan(0, cut1), r);
      d.feed(std::span(stream).subspan(cut1, cut2 - cut1), r);
      d.feed(std::span(stream).subspan(cut2), r);
      ASSERT_EQ(r.payload, whole.payload) << "cut at " << cut1 << ", " << cut2;
      ASSERT_EQ(r.events, whole.events) << "cut at " << cut1 << ", " << cut2;
    }
  }
}

TEST(TelnetCodec, EscapedRandomDataRoundTripsBitExact) {
  std::mt19937 rng(7);
  Bytes data(4096);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0xFF : rng());
  Bytes wire;
  escape_into(data, wire);
  EXPECT_GT(wire.size(), data.size());
  Recorder r;
  Decoder d;
  for (std::size_t at = 0; at < wire.size(); at += 7) d.feed(std::span(wire).subspan(at, std::min<std::size_t>(7, wire.size() - at)), r);
  EXPECT_EQ(r.payload, data);
  EXPECT_TRUE(r.events.empty());
}

TEST(TelnetCodec, SubnegotiationFramesEscapeTheirBody) {
  const Bytes body = {101, 0, 0xFF, 0x10, 0};
  EXPECT_EQ(subnegotiation_frame(kOptComPort, body), (Bytes{kIac, kSb, kOptComPort, 101, 0, kIac, kIac, 0x10, 0, kIac, kSe}));
}

TEST(TelnetCodec, AnOversizedSubnegotiationIsDroppedToItsEndAndTheDataAfterItKept) {
  Bytes stream = {'x', kIac, kSb, kOptComPort};
  for (int i = 0; i < 100; ++i) stream.push_back(static_cast<std::uint8_t>(i));
  stream.insert(stream.end(), {kIac, kSe, 'y'});
  Recorder r;
  Decoder d(16);
  d.feed(stream, r);
  EXPECT_EQ(r.payload, (Bytes{'x', 'y'}));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0], "error at 19: subnegotiation longer than 16 bytes; dropped up to its IAC SE");
  EXPECT_EQ(d.counters().oversized_subnegotiation, 1u);
}

TEST(TelnetCodec, AnIacBeforeANonCommandKeepsTheByteAndSaysWhere) {
  Recorder r;
  Decoder d;
  d.feed(Bytes{'a', kIac, 0x41, 'b'}, r);
  EXPECT_EQ(r.payload, (Bytes{'a', 0x41, 'b'}));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0], "error at 2: IAC followed by 65, which is no Telnet command");
  EXPECT_EQ(d.counters().invalid_iac, 1u);
}

TEST(TelnetCodec, ACommandInsideASubnegotiationEndsItAndIsStillSeen) {
  Recorder r;
  Decoder d;
  d.feed(Bytes{kIac, kSb, kOptComPort, 5, 8, kIac, kWill, kOptSga, 'z'}, r);
  EXPECT_EQ(r.payload, (Bytes{'z'}));
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0], "error at 6: IAC 251 inside a subnegotiation; taken as its end");
  EXPECT_EQ(r.events[1], "sb 44 5 8");
  EXPECT_EQ(r.events[2], "neg 251 3 after 0");
}

TEST(TelnetCodec, TruncatedSequencesAtCloseAreCountedAndEmptyOnesReported) {
  for (const Bytes& tail : {Bytes{kIac}, Bytes{kIac, kDo}, Bytes{kIac, kSb, kOptComPort, 1}}) {
    Recorder r;
    Decoder d;
    d.feed(tail, r);
    d.end(r);
    EXPECT_EQ(d.counters().truncated_at_close, 1u);
    ASSERT_FALSE(r.events.empty());
    EXPECT_NE(r.events.back().find("the connection ended inside"), std::string::npos) << r.events.back();
  }
  Recorder r;
  Decoder d;
  d.feed(Bytes{kIac, kSb, kIac, kSe, kIac, kSe}, r);
  EXPECT_EQ(d.counters().empty_subnegotiation, 2u);
}

}  // namespace
}  // namespace hilbench::telnet
