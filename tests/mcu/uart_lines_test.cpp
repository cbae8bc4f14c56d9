#include <gtest/gtest.h>

#include "mcu/uart_lines.hpp"

namespace hilbench::test {
namespace {

TEST(RxLine, RingBufferHoldsSizeMinusOne) {
  RxLine rx(64);
  int accepted = 0;
  for (int i = 0; i < 70; ++i) accepted += rx.deliver({static_cast<std::uint8_t>(i), i * 40 * kNsPerUs, 0, 0}) ? 1 : 0;
  EXPECT_EQ(accepted, 63);  // Arduino's HardwareSerial: head == tail means empty
  std::vector<RxByte> out;
  rx.take(4, out);
  EXPECT_EQ(out.front().value, 0);
  EXPECT_TRUE(rx.deliver({99, 0, 0, 0}));
}

TEST(TxLine, BytesLeaveBackToBackAtTheByteTime) {
  TxLine tx(64);
  tx.set_byte_time(40 * kNsPerUs);
  std::vector<ScheduledByte> out;
  const std::vector<std::uint8_t> packet(24, 0x55);
  const BenchNs returned = tx.write(packet, 1000 * kNsPerUs, out);
  EXPECT_EQ(returned, 1000 * kNsPerUs) << "24 bytes fit the buffer: Serial.write returns at once";
  ASSERT_EQ(out.size(), 24u);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].release, (1000 + 40 * static_cast<BenchNs>(i + 1)) * kNsPerUs);
}

TEST(TxLine, FullBufferBlocksTheWriter) {
  TxLine tx(64);
  tx.set_byte_time(40 * kNsPerUs);
  std::vector<ScheduledByte> out;
  const std::vector<std::uint8_t> lots(100, 1);
  const BenchNs returned = tx.write(lots, 0, out);
  // 64 may wait (63 in the ring, 1 in UDR) beyond the one shifting out: the call returns when byte 36
  // starts, i.e. after 35 byte-times.
  EXPECT_EQ(returned, 35 * 40 * kNsPerUs);
  EXPECT_EQ(out.back().release, 100 * 40 * kNsPerUs);
}

}  // namespace
}  // namespace hilbench::test
