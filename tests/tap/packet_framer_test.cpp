// The tap's framer (server/tap/packet_framer.hpp) on every kind of device protocol in fixtures/protocols:
// fixed-size binary packets answering fixed-size commands (AeroShield, Furuta, Balboa) and a text
// firmware that streams lines and reads nothing (balboa-text), the bytes arriving in arbitrary pieces as
// a serial line delivers them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "protocol/packet_layout.hpp"
#include "tap/packet_framer.hpp"

namespace hilbench::test {
namespace {

std::vector<std::uint8_t> bytes(const std::string& text) { return {text.begin(), text.end()}; }

// Feeds `all` in pieces of the given sizes, cycling through them.
void feed(PacketFramer& framer, bool device, const std::vector<std::uint8_t>& all, const std::vector<std::size_t>& pieces, BenchNs t) {
  for (std::size_t at = 0, k = 0; at < all.size(); ++k) {
    const std::size_t n = std::min(pieces[k % pieces.size()], all.size() - at);
    const std::span<const std::uint8_t> piece(all.data() + at, n);
    device ? framer.from_device(piece, t) : framer.from_host(piece, t);
    at += n;
  }
}

TEST(PacketFramer, BinaryPacketsAnswerTheOldestCommandAfterTheBannerAndTheBootPacket) {
  for (const char* name : {"aeroshield", "furuta", "balboa"}) {
    const ProtocolSpec protocol = load_protocol(name);
    std::vector<PacketRecord> out;
    PacketFramer framer(protocol, [&](PacketRecord&& r) { out.push_back(std::move(r)); });
    framer.device_reset();
    std::vector<std::uint8_t> device = bytes(protocol.banner);
    const std::size_t packet = protocol.telemetry.size(), command = protocol.command.size();
    for (int p = 0; p < 4; ++p) device.insert(device.end(), packet, static_cast<std::uint8_t>(0x10 + p));
    std::vector<std::uint8_t> host;
    for (int c = 0; c < 3; ++c) host.insert(host.end(), command, static_cast<std::uint8_t>(0xa0 + c));
    feed(framer, false, host, {1, 2, 5}, 100);
    feed(framer, true, device, {3, 7, 1, 11}, 200);
    ASSERT_EQ(out.size(), 4u) << name;
    EXPECT_EQ(framer.banners(), 1u) << name;
    EXPECT_TRUE(out[0].boot_packet) << name;
    EXPECT_TRUE(out[0].command.empty()) << name;
    for (int p = 1; p < 4; ++p) {
      EXPECT_FALSE(out[p].boot_packet) << name;
      EXPECT_EQ(out[p].command, std::vector<std::uint8_t>(command, static_cast<std::uint8_t>(0xa0 + p - 1))) << name << " packet " << p;
      EXPECT_EQ(out[p].telemetry, std::vector<std::uint8_t>(packet, static_cast<std::uint8_t>(0x10 + p))) << name;
      EXPECT_EQ(out[p].command_seen_wall, 100) << name;
    }
    EXPECT_EQ(framer.unanswered(), 0u) << name;
  }
}

TEST(PacketFramer, ADeviceThatDidNotResetSendsPacketsWhereTheBannerWouldBe) {
  const ProtocolSpec protocol = load_protocol("furuta");
  std::vector<PacketRecord> out;
  PacketFramer framer(protocol, [&](PacketRecord&& r) { out.push_back(std::move(r)); });
  framer.device_reset();
  framer.from_device(std::vector<std::uint8_t>(protocol.telemetry.size(), 0x00), 5);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].boot_packet);
  EXPECT_EQ(framer.banners(), 0u);
}

// The Balboa report's own sketch: no commands at all, a tab-separated line every 103 ms at 9600 baud.
TEST(PacketFramer, TextLinesAreOnePacketEachWhereverTheLineBreaks) {
  const ProtocolSpec protocol = load_protocol("balboa-text");
  ASSERT_TRUE(protocol.telemetry_line.has_value());
  std::vector<PacketRecord> out;
  PacketFramer framer(protocol, [&](PacketRecord&& r) { out.push_back(std::move(r)); });
  framer.device_reset();
  const std::vector<std::string> lines{"Starting\r\n", "0.01\t0.00\t0.00\t0.00\t0.00\r\n", "-0.02\t0.01\t1.20\t1.10\t0.00\r\n",
                                       "0.03\t0.02\t1.25\t1.15\t0.00\r\n"};
  std::vector<std::uint8_t> device;
  for (const auto& line : lines) device.insert(device.end(), line.begin(), line.end());
  framer.from_host(bytes("ignored: the sketch never reads"), 1);
  feed(framer, true, device, {1, 4, 9, 2}, 300);  // pieces that split lines and their "\r\n"
  ASSERT_EQ(out.size(), lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(std::string(out[i].telemetry.begin(), out[i].telemetry.end()), lines[i]) << i;
    EXPECT_TRUE(out[i].command.empty()) << i;
  }
  EXPECT_TRUE(out[0].boot_packet);
  EXPECT_EQ(framer.unanswered(), 0u);
}

}  // namespace
}  // namespace hilbench::test
