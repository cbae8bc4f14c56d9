// The codec must put exactly the bytes a firmware struct has on the wire, in either byte order, and
// must be able to pass a received float through bit for bit (the AeroShield echoes its command).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "protocol/packet_codec.hpp"
#include "protocol/packet_layout.hpp"

namespace hilbench::test {
namespace {

using Bytes = std::vector<std::uint8_t>;

// One field of every type, deliberately unaligned (u8 first) so offsets are not multiples of the sizes.
PacketLayout all_types(bool little_endian) {
  return PacketLayout(little_endian ? "all.le" : "all.be",
                      {{"u8", FieldType::u8, 0, "", ""},
                       {"i8", FieldType::i8, 0, "", ""},
                       {"u16", FieldType::u16, 0, "", ""},
                       {"i16", FieldType::i16, 0, "", ""},
                       {"u32", FieldType::u32, 0, "", ""},
                       {"i32", FieldType::i32, 0, "", ""},
                       {"f32", FieldType::f32, 0, "", ""},
                       {"f64", FieldType::f64, 0, "", ""}},
                      little_endian);
}

Bytes to_vector(std::span<const std::uint8_t> s) { return Bytes(s.begin(), s.end()); }

class CodecBothEndians : public ::testing::TestWithParam<bool> {};

TEST_P(CodecBothEndians, RoundTripsEveryType) {
  PacketBuffer p(all_types(GetParam()));
  ASSERT_EQ(p.size(), 1U + 1 + 2 + 2 + 4 + 4 + 4 + 8);
  const auto& L = p.layout();
  struct Case {
    const char* field;
    std::vector<double> values;
  };
  const std::vector<Case> cases{
      {"u8", {0, 1, 127, 128, 255}},
      {"i8", {-128, -1, 0, 1, 127}},
      {"u16", {0, 0x1234, 65535}},
      {"i16", {-32768, -2, 0, 32767}},
      {"u32", {0, 0x01020304, 4294967295.0}},
      {"i32", {-2147483648.0, -1, 0, 2147483647.0}},
      {"f32", {0.0, -0.0, 1.5, -0x1.2p-9 /* exact in f32 */, static_cast<double>(FLT_MAX), static_cast<double>(FLT_TRUE_MIN),
               std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}},
      {"f64", {std::numbers::pi, -1e-300, std::numeric_limits<double>::denorm_min(), DBL_MAX,
               -std::numeric_limits<double>::infinity()}},
  };
  for (const auto& c : cases) {
    const std::size_t i = L.index_of(c.field);
    for (const double v : c.values) {
      p.set_number(i, v);
      EXPECT_EQ(p.get_number(i), v) << c.field << " " << v;
      EXPECT_EQ(std::signbit(p.get_number(i)), std::signbit(v)) << c.field << " " << v;
    }
  }
  // Neighbours are untouched by a write: write all, then read all.
  p.set_number(L.index_of("u8"), 200);
  p.set_number(L.index_of("i8"), -100);
  p.set_number(L.index_of("u16"), 50000);
  p.set_number(L.index_of("i16"), -30000);
  p.set_number(L.index_of("u32"), 3000000000.0);
  p.set_number(L.index_of("i32"), -2000000000.0);
  p.set_number(L.index_of("f32"), 0.1);
  p.set_number(L.index_of("f64"), 0.1);
  EXPECT_EQ(p.get_unsigned(L.index_of("u8")), 200U);
  EXPECT_EQ(p.get_signed(L.index_of("i8")), -100);
  EXPECT_EQ(p.get_unsigned(L.index_of("u16")), 50000U);
  EXPECT_EQ(p.get_signed(L.index_of("i16")), -30000);
  EXPECT_EQ(p.get_unsigned(L.index_of("u32")), 3000000000U);
  EXPECT_EQ(p.get_signed(L.index_of("i32")), -2000000000);
  EXPECT_EQ(p.get_number(L.index_of("f32")), static_cast<double>(0.1F));
  EXPECT_EQ(p.get_number(L.index_of("f64")), 0.1);

  // Bytes survive a trip through assign() into a second buffer.
  PacketBuffer q(all_types(GetParam()));
  q.assign(p.bytes());
  EXPECT_EQ(q.to_json(), p.to_json());
}

TEST_P(CodecBothEndians, NanPayloadEchoedBitForBit) {
  const bool le = GetParam();
  const PacketLayout layout("echo", {{"control", FieldType::f32, 0, "%", ""}, {"wide", FieldType::f64, 0, "", ""}},
                            le);
  for (const std::uint32_t bits : {0x7fc12345U, 0x7f800001U, 0xffc00000U}) {
    // The bytes as they arrive on the wire.
    Bytes wire(4);
    for (std::size_t k = 0; k < 4; ++k) wire[le ? k : 3 - k] = static_cast<std::uint8_t>(bits >> (8 * k));
    PacketBuffer received(layout);
    received.set_raw(0, wire);
    EXPECT_EQ(received.get_unsigned(0), bits);
    EXPECT_TRUE(std::isnan(received.get_number(0)));

    PacketBuffer reply(layout);
    reply.set_raw(0, received.raw(0));
    EXPECT_EQ(to_vector(reply.raw(0)), wire);
    EXPECT_EQ(reply.get_unsigned(0), bits);
    // set_unsigned on a float field is the same raw-bits path.
    PacketBuffer via_bits(layout);
    via_bits.set_unsigned(0, bits);
    EXPECT_EQ(to_vector(via_bits.raw(0)), wire);
  }
  PacketBuffer p(layout);
  p.set_unsigned(1, 0x7ff0000000000001ULL);  // signalling f64 NaN
  EXPECT_EQ(p.get_unsigned(1), 0x7ff0000000000001ULL);
}

INSTANTIATE_TEST_SUITE_P(PacketCodec, CodecBothEndians, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "little" : "big"; });

TEST(PacketCodec, KnownByteVectors) {
  const PacketLayout le("le", {{"f", FieldType::f32, 0, "", ""}, {"u", FieldType::u32, 0, "", ""},
                               {"s", FieldType::i16, 0, "", ""}, {"d", FieldType::f64, 0, "", ""}},
                        true);
  const PacketLayout be("be", le.fields(), false);
  PacketBuffer a(le), b(be);
  for (PacketBuffer* p : {&a, &b}) {
    p->set_number(0, 1.0);
    p->set_unsigned(1, 0x01020304U);
    p->set_number(2, -2);
    p->set_number(3, 1.0);
  }
  EXPECT_EQ(to_vector(a.raw(0)), (Bytes{0x00, 0x00, 0x80, 0x3f}));
  EXPECT_EQ(to_vector(b.raw(0)), (Bytes{0x3f, 0x80, 0x00, 0x00}));
  EXPECT_EQ(to_vector(a.raw(1)), (Bytes{0x04, 0x03, 0x02, 0x01}));
  EXPECT_EQ(to_vector(b.raw(1)), (Bytes{0x01, 0x02, 0x03, 0x04}));
  EXPECT_EQ(to_vector(a.raw(2)), (Bytes{0xfe, 0xff}));
  EXPECT_EQ(to_vector(b.raw(2)), (Bytes{0xff, 0xfe}));
  EXPECT_EQ(to_vector(a.raw(3)), (Bytes{0, 0, 0, 0, 0, 0, 0xf0, 0x3f}));
  EXPECT_EQ(to_vector(b.raw(3)), (Bytes{0x3f, 0xf0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(to_vector(a.bytes()), (Bytes{0x00, 0x00, 0x80, 0x3f, 0x04, 0x03, 0x02, 0x01, 0xfe, 0xff,
                                         0, 0, 0, 0, 0, 0, 0xf0, 0x3f}));
  EXPECT_EQ(a.get_unsigned(0), 0x3f800000U);
}

// One AeroShield telemetry packet, written by hand from docs/reference/aeroshield-mcu.md section 1.
TEST(PacketCodec, AeroshieldTelemetryPacket) {
  const ProtocolSpec spec = load_protocol("aeroshield");
  PacketBuffer command(spec.command);
  command.assign(Bytes{0x00, 0x00, 0x48, 0x42});  // 50.0f
  EXPECT_EQ(command.get_number(spec.command.index_of("control")), 50.0);

  PacketBuffer t(spec.telemetry);
  const auto& L = spec.telemetry;
  t.set_number(L.index_of("time"), 1000000);                        // 0x000f4240
  t.set_number(L.index_of("output"), -2.0);                         // 0xc0000000
  t.set_raw(L.index_of("control"), command.raw(0));                 // echo
  t.set_number(L.index_of("potentiometer"), 100.0 * 512 / 1024);    // 50.0f
  t.set_number(L.index_of("control_time"), 1000052);                // 0x000f4274
  t.set_number(L.index_of("dt"), 10000);                            // 0x00002710
  EXPECT_EQ(to_vector(t.bytes()), (Bytes{0x40, 0x42, 0x0f, 0x00, 0x00, 0x00, 0x00, 0xc0, 0x00, 0x00, 0x48, 0x42,
                                         0x00, 0x00, 0x48, 0x42, 0x74, 0x42, 0x0f, 0x00, 0x10, 0x27, 0x00, 0x00}));
  EXPECT_EQ(t.to_json(), (nlohmann::json{{"time", 1000000}, {"output", -2.0}, {"control", 50.0},
                                         {"potentiometer", 50.0}, {"control_time", 1000052}, {"dt", 10000}}));
}

TEST(PacketCodec, SetUnsignedWrapsToFieldWidth) {
  PacketBuffer p(all_types(true));
  const auto& L = p.layout();
  p.set_unsigned(L.index_of("u8"), 0x1ff);
  EXPECT_EQ(p.get_unsigned(L.index_of("u8")), 0xffU);
  p.set_unsigned(L.index_of("u16"), 0x12345);
  EXPECT_EQ(p.get_unsigned(L.index_of("u16")), 0x2345U);
  p.set_unsigned(L.index_of("u32"), (1ULL << 32U) + 5);
  EXPECT_EQ(p.get_unsigned(L.index_of("u32")), 5U);
  p.set_unsigned(L.index_of("i8"), 0x80);
  EXPECT_EQ(p.get_signed(L.index_of("i8")), -128);
  EXPECT_EQ(p.get_unsigned(L.index_of("i8")), 0x80U);  // the bit pattern, zero-extended
  p.set_unsigned(L.index_of("i32"), 0xffffffffULL);
  EXPECT_EQ(p.get_signed(L.index_of("i32")), -1);
  EXPECT_EQ(p.get_number(L.index_of("i32")), -1.0);
  // micros() wrap-around: the AVR counter is u32, so 2^32 + 8 us reads as 8.
  p.set_unsigned(L.index_of("u32"), 4294967296ULL + 8);
  EXPECT_EQ(p.get_number(L.index_of("u32")), 8.0);
}

TEST(PacketCodec, SetNumberTruncatesThenWraps) {
  PacketBuffer p(all_types(false));
  const auto& L = p.layout();
  const auto u8 = L.index_of("u8"), i8 = L.index_of("i8"), u32 = L.index_of("u32"), i16 = L.index_of("i16");
  p.set_number(u8, 3.9);
  EXPECT_EQ(p.get_unsigned(u8), 3U);
  p.set_number(i8, -3.9);
  EXPECT_EQ(p.get_signed(i8), -3);
  p.set_number(u8, -1);
  EXPECT_EQ(p.get_unsigned(u8), 255U);
  p.set_number(u8, 256.7);
  EXPECT_EQ(p.get_unsigned(u8), 0U);
  p.set_number(i8, 200);
  EXPECT_EQ(p.get_signed(i8), -56);
  p.set_number(i16, 40000);
  EXPECT_EQ(p.get_signed(i16), 40000 - 65536);
  p.set_number(u32, 4294967296.0 + 7);
  EXPECT_EQ(p.get_unsigned(u32), 7U);
  p.set_number(u32, 18446744073709549568.0);  // largest double below 2^64
  EXPECT_EQ(p.get_unsigned(u32), 18446744073709549568ULL & 0xffffffffULL);
  p.set_number(u32, -9223372036854775808.0);  // -2^63
  EXPECT_EQ(p.get_unsigned(u32), 0U);
  EXPECT_THROW(p.set_number(u32, 18446744073709551616.0), std::out_of_range);
  EXPECT_THROW(p.set_number(u8, std::nan("")), std::out_of_range);
  EXPECT_THROW(p.set_number(i8, -std::numeric_limits<double>::infinity()), std::out_of_range);
  EXPECT_THROW(p.set_number(i8, -1e19), std::out_of_range);
}

TEST(PacketCodec, FloatOverflowRoundsLikeIeee) {
  PacketBuffer p(all_types(true));
  const auto f32 = p.layout().index_of("f32");
  p.set_number(f32, static_cast<double>(FLT_MAX) * (1 + 1e-9));
  EXPECT_EQ(p.get_number(f32), static_cast<double>(FLT_MAX));
  p.set_number(f32, -1e39);
  EXPECT_EQ(p.get_number(f32), -std::numeric_limits<double>::infinity());
  p.set_number(f32, 1e-50);
  EXPECT_EQ(p.get_number(f32), 0.0);
  p.set_number(f32, std::nan(""));
  EXPECT_TRUE(std::isnan(p.get_number(f32)));
}

TEST(PacketCodec, ToJsonSpellsNonFiniteFloats) {
  PacketBuffer p(all_types(true));
  const auto& L = p.layout();
  p.set_number(L.index_of("f32"), std::nan(""));
  p.set_number(L.index_of("f64"), -std::numeric_limits<double>::infinity());
  p.set_number(L.index_of("i8"), -5);
  p.set_number(L.index_of("u32"), 4000000000.0);
  const nlohmann::json j = p.to_json();
  EXPECT_EQ(j["f32"], "nan");
  EXPECT_EQ(j["f64"], "-inf");
  EXPECT_EQ(j["i8"], -5);
  EXPECT_EQ(j["u32"], 4000000000U);
  EXPECT_EQ(j.size(), L.fields().size());
  p.set_number(L.index_of("f64"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.to_json()["f64"], "inf");
}

TEST(PacketCodec, MisuseThrows) {
  PacketBuffer p(all_types(true));
  EXPECT_EQ(to_vector(p.bytes()), Bytes(p.layout().size(), 0));  // zero-filled at construction
  EXPECT_THROW(p.assign(Bytes(p.size() - 1)), std::invalid_argument);
  EXPECT_THROW(p.assign(Bytes(p.size() + 1)), std::invalid_argument);
  EXPECT_THROW(p.set_raw(p.layout().index_of("f32"), Bytes(8)), std::invalid_argument);
  EXPECT_THROW((void)p.get_signed(p.layout().index_of("f64")), std::invalid_argument);
  EXPECT_THROW(p.set_number(99, 1.0), std::out_of_range);
  EXPECT_THROW((void)p.get_number(99), std::out_of_range);
  p.set_number(0, 7);
  p.clear();
  EXPECT_EQ(p.get_unsigned(0), 0U);
}

}  // namespace
}  // namespace hilbench::test
