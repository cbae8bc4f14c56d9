// The AS5600 register-map model: quantisation, the programmed output range, the AeroShield calibration,
// STATUS, and the I²C byte stream a TWI master would exchange with it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <stdexcept>

#include "plant/sensors/aeroshield_angle.hpp"
#include "plant/sensors/as5600.hpp"

namespace hilbench::test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kRadPerStep = 2.0 * kPi / 4096.0;
constexpr double kAeroStepDeg = 270.0 / 4096.0;  // one ANGLE code over the AeroShield's 270° range
constexpr std::uint8_t kSlaW = As5600::kI2cAddress << 1;
constexpr std::uint8_t kSlaR = (As5600::kI2cAddress << 1) | 1;

// Mid-step angle of raw step k, away from the floor() boundaries.
double mid_step(int k) { return (k + 0.5) * kRadPerStep; }

void write12(As5600& s, std::uint8_t high_address, std::uint16_t v) {
  s.write_register(high_address, static_cast<std::uint8_t>(v >> 8));
  s.write_register(static_cast<std::uint8_t>(high_address + 1), static_cast<std::uint8_t>(v & 0xFF));
}

std::uint16_t read12(const As5600& s, std::uint8_t high_address) {
  return static_cast<std::uint16_t>((s.read_register(high_address) << 8) |
                                    s.read_register(static_cast<std::uint8_t>(high_address + 1)));
}

// --- quantisation and full-turn output ---

TEST(As5600, RawAngleIsFloorOfTheTurnFractionTimes4096) {
  As5600 s;
  const struct {
    double rad;
    std::uint16_t raw;
  } cases[] = {
      {0.0, 0},
      {kPi / 2, 1024},
      {kPi, 2048},
      {3 * kPi / 2 + mid_step(0), 3072},
      {mid_step(1), 1},
      {mid_step(4095), 4095},
      {1.0 * kRadPerStep - 1e-9, 0},  // just below a step boundary: floor, not round
      {2 * kPi, 0},                   // one full turn wraps
      {4 * kPi + mid_step(100), 100},  // several turns wrap
      {-kPi / 2 + mid_step(0), 3072},  // negative angles wrap to [0, 2π)
      {-mid_step(0), 4095},           // just below zero is the last step, not step 0
      {-1e-12, 4095},
      {-6 * kPi - kPi / 2 + mid_step(0), 3072},
      {0.3, 195},  // 0.3 / 2π · 4096 = 195.57
      {5.9, 3846},  // 5.9 / 2π · 4096 = 3846.17
  };
  for (const auto& c : cases) {
    s.set_magnet_angle(c.rad);
    EXPECT_EQ(s.read_raw_angle(), c.raw) << "angle " << c.rad << " rad";
    EXPECT_EQ(read12(s, As5600::kRawAngleHi), c.raw) << "registers 0x0C/0x0D at " << c.rad << " rad";
    EXPECT_GE(s.magnet_angle(), 0.0);
    EXPECT_LT(s.magnet_angle(), 2 * kPi);
  }
}

TEST(As5600, RawAngleRegistersHoldTwelveBitsHighByteFirst) {
  As5600 s;
  s.set_magnet_angle(mid_step(0xABC));
  EXPECT_EQ(s.read_register(As5600::kRawAngleHi), 0x0A);  // bits 11:8 only
  EXPECT_EQ(s.read_register(As5600::kRawAngleLo), 0xBC);
}

TEST(As5600, UnprogrammedChipOutputsTheFullTurnSoAngleEqualsRawAngle) {
  // A fresh chip (ZPOS = MPOS = MANG = 0) has the default 360° range: ANGLE = RAW ANGLE at every angle,
  // including the boundaries where floor() of the continuous angle could disagree with RAW if the two were
  // computed differently.
  As5600 s;
  EXPECT_EQ(s.range_steps(), 4096);
  for (double deg = -400.0; deg <= 400.0; deg += 0.37) {
    s.set_magnet_angle(deg * kRadPerDeg);
    ASSERT_EQ(s.read_angle(), s.read_raw_angle()) << deg << " deg";
  }
  for (int k = 0; k < 4096; k += 7) {
    s.set_magnet_angle(k * kRadPerStep);  // exactly on a step boundary
    ASSERT_EQ(s.read_angle(), s.read_raw_angle()) << "step " << k;
  }
}

TEST(As5600, NonFiniteMagnetAngleIsRejected) {
  // A NaN would otherwise become an arbitrary register value; a diverged plant must be loud.
  As5600 s;
  EXPECT_THROW(s.set_magnet_angle(std::nan("")), std::invalid_argument);
  EXPECT_THROW(s.set_magnet_angle(INFINITY), std::invalid_argument);
}

TEST(As5600, ValuesLatchWhenTheAngleIsSetNotWhenRead) {
  // The caller models the sampling instant: reading twice without a new sample gives the same value.
  As5600 s;
  s.set_magnet_angle(1.0);
  const auto first = s.read_raw_angle();
  EXPECT_EQ(s.read_raw_angle(), first);
  s.set_magnet_angle(2.0);
  EXPECT_NE(s.read_raw_angle(), first);
}

// --- the programmed range ---

TEST(As5600, ZposAloneShiftsTheZeroOfAFullTurn) {
  As5600 s;
  write12(s, As5600::kZposHi, 1000);
  s.set_magnet_angle(mid_step(1500));
  EXPECT_EQ(s.read_angle(), 500);
  s.set_magnet_angle(mid_step(200));  // below ZPOS wraps round the turn
  EXPECT_EQ(s.read_angle(), (200 - 1000 + 4096));
}

TEST(As5600, MangDefinesTheRangeFromZpos) {
  // ZPOS = 0, MANG = 2048 (180°): 90° is half the range, so ANGLE 2048.
  As5600 s;
  write12(s, As5600::kMangHi, 2048);
  EXPECT_EQ(s.range_steps(), 2048);
  s.set_magnet_angle(kPi / 2);
  EXPECT_EQ(s.read_angle(), 2048);
  s.set_magnet_angle(kPi / 4);
  EXPECT_EQ(s.read_angle(), 1024);
}

TEST(As5600, MposOfZeroIsAValidStopPosition) {
  // The range source is the register written last, so MPOS = 0 with ZPOS = 1024 is a 3072-step range, not
  // the full turn a "MPOS != 0 means programmed" rule would give.
  As5600 s;
  write12(s, As5600::kZposHi, 1024);
  write12(s, As5600::kMposHi, 0);
  EXPECT_EQ(s.range_steps(), 3072);
  // And MANG written afterwards takes over.
  write12(s, As5600::kMangHi, 1024);
  EXPECT_EQ(s.range_steps(), 1024);
}

TEST(As5600, AnglesInTheDeadZoneSaturateAtTheNearerEnd) {
  // ZPOS 0, MPOS 2048: the dead zone is 180°..360°; its first half (nearer MPOS) reads 4095, its second
  // half (nearer ZPOS, i.e. just below 0°) reads 0 (datasheet figure 28: the discontinuity sits λ = half
  // the dead zone away from both ends).
  As5600 s;
  write12(s, As5600::kMposHi, 2048);
  s.set_magnet_angle(179.99 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 4095);
  s.set_magnet_angle(180.5 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 4095);
  s.set_magnet_angle(269.0 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 4095);
  s.set_magnet_angle(271.0 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 0);
  s.set_magnet_angle(-0.5 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 0);
  s.set_magnet_angle(0.01 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 0);  // inside the range again, at its start
}

TEST(As5600, ContinuousScalingKeepsEveryCodeOverAReducedRange) {
  // 270° range: sweeping 10° in 0.005° steps must visit consecutive ANGLE codes without gaps, about
  // 10 / (270/4096) = 151.7 of them (this is the 12-bit-over-the-range reading the AeroShield uses).
  As5600 s;
  write12(s, As5600::kMposHi, 3072);
  std::set<std::uint16_t> codes;
  int previous = -1;
  for (double deg = 100.0; deg < 110.0; deg += 0.005) {
    s.set_magnet_angle(deg * kRadPerDeg);
    const int a = s.read_angle();
    if (previous >= 0) {
      ASSERT_LE(a - previous, 1) << "gap at " << deg << " deg";
    }
    previous = a;
    codes.insert(static_cast<std::uint16_t>(a));
  }
  EXPECT_NEAR(static_cast<double>(codes.size()), 10.0 / kAeroStepDeg, 1.5);
}

TEST(As5600, RawQuantisedScalingHasOnlyRangeOver360Times4096Codes) {
  // The datasheet's other reading (pages 19, 26): ANGLE derived from the 12-bit RAW ANGLE, so a 270° range
  // has 3072 distinct codes and ANGLE advances by 1 or 2 codes per raw step (4/3 on average).
  As5600 s(As5600Scaling::raw_quantised);
  write12(s, As5600::kMposHi, 3072);
  std::set<std::uint16_t> codes;
  int previous = -1;
  for (double deg = 100.0; deg < 110.0; deg += 0.005) {
    s.set_magnet_angle(deg * kRadPerDeg);
    const int a = s.read_angle();
    if (previous >= 0) {
      ASSERT_LE(a - previous, 2) << deg << " deg";
    }
    previous = a;
    codes.insert(static_cast<std::uint16_t>(a));
  }
  EXPECT_NEAR(static_cast<double>(codes.size()), 10.0 / (360.0 / 4096.0), 1.5);
  // Over a full turn both scalings agree.
  As5600 full(As5600Scaling::raw_quantised);
  full.set_magnet_angle(2.5);
  EXPECT_EQ(full.read_angle(), full.read_raw_angle());
}

// --- the AeroShield calibration ---

class As5600AeroShieldCalibration : public ::testing::TestWithParam<double> {};

TEST_P(As5600AeroShieldCalibration, RangeOf270DegreesAroundTheRestingAngle) {
  // Both resting angles put the 270° range across the 0/4096 wrap of the magnet: at 0.3 rad ZPOS wraps
  // (195 − 683 → 3608), at 5.9 rad MPOS wraps (3846 + 2389 → 2139).
  const double rest = GetParam();
  As5600 s;
  s.set_magnet_angle(rest);
  const int raw = s.read_raw_angle();
  program_range_around(s, As5600RangeCalibration{});
  EXPECT_EQ(s.zpos(), (raw - 683 + 4096) % 4096);
  EXPECT_EQ(s.mpos(), (raw + 2389) % 4096);
  EXPECT_EQ(s.range_steps(), 3072);

  // The resting angle is 60° into the 270° range: 60/270 · 4096 = 910.2 codes. ZPOS is rounded to whole
  // raw steps and the magnet sits somewhere inside its raw step, so ANGLE is 910 or 911.
  const std::uint16_t boot = s.read_angle();
  EXPECT_NEAR(boot, 910.2, 1.5);
  EXPECT_NEAR(aeroshield_degrees(boot, boot), 0.0, 1e-12);

  // Moving the magnet reads back the motion within one ANGLE code (0.0659°).
  for (const double move_deg : {90.0, -50.0, 150.0, 1.0, -1.0, 200.0}) {
    s.set_magnet_angle(rest + move_deg * kRadPerDeg);
    EXPECT_NEAR(aeroshield_degrees(s.read_angle(), boot), move_deg, kAeroStepDeg) << "moved " << move_deg;
  }

  // Beyond the range the reading saturates instead of wrapping: 230° above rest is in the dead zone's half
  // nearer MPOS (4095), 80° below rest in the half nearer ZPOS (0).
  s.set_magnet_angle(rest + 230.0 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 4095);
  s.set_magnet_angle(rest - 80.0 * kRadPerDeg);
  EXPECT_EQ(s.read_angle(), 0);
}

INSTANTIATE_TEST_SUITE_P(As5600, As5600AeroShieldCalibration, ::testing::Values(0.3, 5.9));

TEST(As5600AeroShield, OneAngleCodeIs270Over4096Degrees) {
  EXPECT_DOUBLE_EQ(aeroshield_degrees(1001, 1000), 270.0 / 4096.0);
  EXPECT_DOUBLE_EQ(aeroshield_degrees(910, 1820), -910.0 * 270.0 / 4096.0);
  EXPECT_DOUBLE_EQ(aeroshield_degrees_per_step(), 270.0 / 4096.0);
  // The calibration-aware overload: 90° + 90° = 1024 + 1024 raw steps → 180/4096° per code.
  EXPECT_DOUBLE_EQ(aeroshield_degrees(1001, 1000, As5600RangeCalibration{90.0, 90.0}), 180.0 / 4096.0);
}

TEST(As5600AeroShield, SmallestMagnetMotionThatChangesTheReadingIsOneCode) {
  // Step size in the physical world: moving the magnet by one code's worth (270/4096°) changes ANGLE by
  // exactly one, and the reading moves by exactly 270/4096°.
  As5600 s;
  s.set_magnet_angle(1.0);
  program_range_around(s, 60.0, 210.0);
  const std::uint16_t boot = s.read_angle();
  s.set_magnet_angle(1.0 + 30.0 * kRadPerDeg);
  const std::uint16_t a0 = s.read_angle();
  s.set_magnet_angle(1.0 + (30.0 + kAeroStepDeg) * kRadPerDeg);
  const std::uint16_t a1 = s.read_angle();
  EXPECT_EQ(a1, a0 + 1);
  EXPECT_DOUBLE_EQ(aeroshield_degrees(a1, boot) - aeroshield_degrees(a0, boot), kAeroStepDeg);
}

TEST(As5600AeroShield, RestingAngleThatPutsMposAtZeroStillGives270Degrees) {
  // raw 1707 + 2389 = 4096 → MPOS = 0; the range must still be 3072 steps.
  As5600 s;
  s.set_magnet_angle(mid_step(1707));
  program_range_around(s);
  EXPECT_EQ(s.mpos(), 0);
  EXPECT_EQ(s.range_steps(), 3072);
  const std::uint16_t boot = s.read_angle();
  s.set_magnet_angle(mid_step(1707) + 90.0 * kRadPerDeg);
  EXPECT_NEAR(aeroshield_degrees(s.read_angle(), boot), 90.0, kAeroStepDeg);
}

// --- STATUS, AGC, MAGNITUDE ---

TEST(As5600, StatusAgcAndMagnitudeFollowTheMagnetField) {
  As5600 s;
  // Power-up default: magnet detected, AGC mid-range (5 V), plausible magnitude.
  EXPECT_EQ(s.read_register(As5600::kStatus), As5600::kStatusMd);
  EXPECT_EQ(s.read_register(As5600::kAgc), 128);
  EXPECT_EQ(read12(s, As5600::kMagnitudeHi), 2000);

  // Magnet lost (fault injection): MD cleared, ML set, AGC pinned at maximum gain.
  s.set_magnet_field(As5600MagnetField::lost());
  EXPECT_EQ(s.read_register(As5600::kStatus), As5600::kStatusMl);
  EXPECT_EQ(s.read_register(As5600::kAgc), 255);
  EXPECT_EQ(read12(s, As5600::kMagnitudeHi), 0);

  s.set_magnet_field(As5600MagnetField::weak());
  EXPECT_EQ(s.read_register(As5600::kStatus), As5600::kStatusMd | As5600::kStatusMl);
  s.set_magnet_field(As5600MagnetField::strong());
  EXPECT_EQ(s.read_register(As5600::kStatus), As5600::kStatusMd | As5600::kStatusMh);
  EXPECT_EQ(s.read_register(As5600::kAgc), 0);

  // MAGNITUDE is a 12-bit register.
  As5600MagnetField f;
  f.magnitude = 0xFABC;
  s.set_magnet_field(f);
  EXPECT_EQ(read12(s, As5600::kMagnitudeHi), 0x0ABC);
  s.set_magnet_field(As5600MagnetField::nominal());
  EXPECT_EQ(s.read_register(As5600::kStatus), As5600::kStatusMd);
}

// --- register map ---

TEST(As5600, UnmappedAndWriteOnlyRegistersReadZero) {
  As5600 s;
  s.set_magnet_angle(2.0);
  for (const std::uint8_t a : {0x09, 0x0A, 0x10, 0x19, 0x1D, 0x80, 0xFE, 0xFF}) {
    EXPECT_EQ(s.read_register(a), 0) << "address " << int(a);
    EXPECT_FALSE(As5600::is_mapped(a) && a != As5600::kBurn) << "address " << int(a);
  }
}

TEST(As5600, ReadOnlyRegistersIgnoreWrites) {
  As5600 s;
  s.set_magnet_angle(2.0);
  const auto raw = s.read_raw_angle();
  const auto angle = s.read_angle();
  for (const std::uint8_t a : {0x00, 0x0B, 0x0C, 0x0D, 0x0E, 0x0F, 0x1A, 0x1B, 0x1C}) s.write_register(a, 0x5A);
  EXPECT_EQ(s.read_raw_angle(), raw);
  EXPECT_EQ(s.read_angle(), angle);
  EXPECT_EQ(s.read_register(As5600::kZmco), 0);
  EXPECT_EQ(s.read_register(As5600::kStatus), As5600::kStatusMd);
  EXPECT_EQ(s.read_register(As5600::kAgc), 128);
}

TEST(As5600, WritableRegistersKeepOnlyTheirImplementedBits) {
  As5600 s;
  s.write_register(As5600::kZposHi, 0xFF);  // ZPOS(11:8)
  s.write_register(As5600::kZposLo, 0xFF);
  EXPECT_EQ(s.read_register(As5600::kZposHi), 0x0F);
  EXPECT_EQ(s.zpos(), 0x0FFF);
  s.write_register(As5600::kConfHi, 0xFF);  // WD, FTH(2:0), SF(1:0): 6 bits
  s.write_register(As5600::kConfLo, 0xA5);  // PWMF, OUTS, HYST, PM: all 8 bits
  EXPECT_EQ(s.read_register(As5600::kConfHi), 0x3F);
  EXPECT_EQ(s.read_register(As5600::kConfLo), 0xA5);
  EXPECT_EQ(s.conf(), 0x3FA5);
  // Writing one byte leaves the other alone.
  s.write_register(As5600::kConfHi, 0x01);
  EXPECT_EQ(s.conf(), 0x01A5);
}

TEST(As5600, BurnCommandsAreAcceptedCountedAndChangeNothingElse) {
  As5600 s;
  write12(s, As5600::kZposHi, 100);
  s.write_register(As5600::kBurn, As5600::kBurnAngle);
  s.write_register(As5600::kBurn, As5600::kBurnSetting);
  s.write_register(As5600::kBurn, 0x12);  // not a command
  EXPECT_EQ(s.burn_angle_commands(), 1);
  EXPECT_EQ(s.burn_setting_commands(), 1);
  EXPECT_EQ(s.zmco(), 1);  // ZMCO counts BURN_ANGLE as on the chip
  EXPECT_EQ(s.zpos(), 100);
  EXPECT_EQ(s.read_register(As5600::kBurn), 0);  // write-only
  // ZMCO saturates at 3, and BURN_ANGLE without a magnet does not execute (but is still counted).
  for (int i = 0; i < 5; ++i) s.write_register(As5600::kBurn, As5600::kBurnAngle);
  EXPECT_EQ(s.read_register(As5600::kZmco), 3);
  As5600 no_magnet;
  no_magnet.set_magnet_field(As5600MagnetField::lost());
  no_magnet.write_register(As5600::kBurn, As5600::kBurnAngle);
  EXPECT_EQ(no_magnet.burn_angle_commands(), 1);
  EXPECT_EQ(no_magnet.zmco(), 0);
}

// --- I²C ---

TEST(As5600I2c, SetPointerThenReadAngleHighAndLowByte) {
  // What Wire.beginTransmission(0x36); write(0x0E); endTransmission(); requestFrom(0x36, 2) puts on the bus.
  As5600 s;
  write12(s, As5600::kMposHi, 3072);
  s.set_magnet_angle(2.0);
  const std::uint16_t angle = s.read_angle();
  ASSERT_GT(angle, 0x00FF);  // so the high byte is not trivially zero

  s.i2c_start();
  EXPECT_TRUE(s.i2c_write(kSlaW));
  EXPECT_TRUE(s.i2c_write(As5600::kAngleHi));
  s.i2c_stop();
  s.i2c_start();
  EXPECT_TRUE(s.i2c_write(kSlaR));
  const std::uint8_t hi = s.i2c_read();
  const std::uint8_t lo = s.i2c_read();
  s.i2c_stop();
  EXPECT_EQ(hi, angle >> 8);
  EXPECT_EQ(lo, angle & 0xFF);
}

TEST(As5600I2c, OutputPairsAreReReadWithoutReloadingThePointer) {
  // Datasheet: ANGLE, RAW ANGLE and MAGNITUDE suppress the pointer increment when read from their high
  // byte, so polling needs no pointer write. The pointer goes 0x0C → 0x0D → 0x0C.
  As5600 s;
  s.set_magnet_angle(mid_step(0x9AB));
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaW));
  ASSERT_TRUE(s.i2c_write(As5600::kRawAngleHi));
  s.i2c_start();  // repeated START
  ASSERT_TRUE(s.i2c_write(kSlaR));
  EXPECT_EQ(s.i2c_read(), 0x09);
  EXPECT_EQ(s.i2c_read(), 0xAB);
  EXPECT_EQ(s.address_pointer(), As5600::kRawAngleHi);
  s.i2c_stop();
  // A new sample, a new read transaction, no pointer write.
  s.set_magnet_angle(mid_step(0x123));
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaR));
  EXPECT_EQ(s.i2c_read(), 0x01);
  EXPECT_EQ(s.i2c_read(), 0x23);
  EXPECT_EQ(s.i2c_read(), 0x01);  // and on, within one transaction
  s.i2c_stop();
  // Starting at a low byte is not special: the pointer just increments (0x0D → 0x0E).
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaW));
  ASSERT_TRUE(s.i2c_write(As5600::kRawAngleLo));
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaR));
  EXPECT_EQ(s.i2c_read(), 0x23);
  EXPECT_EQ(s.address_pointer(), As5600::kAngleHi);
  s.i2c_stop();
}

TEST(As5600I2c, OrdinaryRegistersAutoIncrementAndWrapAtTheEndOfTheMap) {
  As5600 s;
  write12(s, As5600::kZposHi, 0x345);
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaW));
  ASSERT_TRUE(s.i2c_write(As5600::kZposHi));
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaR));
  EXPECT_EQ(s.i2c_read(), 0x03);
  EXPECT_EQ(s.i2c_read(), 0x45);
  EXPECT_EQ(s.address_pointer(), As5600::kMposHi);
  s.i2c_stop();
  // "Sequential reads over the whole address range are possible including address overflow."
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaW));
  EXPECT_TRUE(s.i2c_write(0xFF));
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaR));
  EXPECT_EQ(s.i2c_read(), 0);     // BURN reads 0
  EXPECT_EQ(s.i2c_read(), 0);     // ZMCO
  EXPECT_EQ(s.i2c_read(), 0x03);  // ZPOS high
  s.i2c_stop();
}

TEST(As5600I2c, WritingZposOverTheBusTakesEffect) {
  // Wire.beginTransmission(0x36); write(0x01); write(hi); write(lo); endTransmission(): one page write,
  // the pointer auto-increments from ZPOS high to ZPOS low.
  As5600 s;
  s.set_magnet_angle(mid_step(1500));
  EXPECT_EQ(s.read_angle(), 1500);
  s.i2c_start();
  EXPECT_TRUE(s.i2c_write(kSlaW));
  EXPECT_TRUE(s.i2c_write(As5600::kZposHi));
  EXPECT_TRUE(s.i2c_write(0x03));
  EXPECT_TRUE(s.i2c_write(0xE8));  // ZPOS = 1000
  s.i2c_stop();
  EXPECT_EQ(s.zpos(), 1000);
  EXPECT_EQ(s.read_angle(), 500);  // the new zero applies to the next read
  EXPECT_EQ(s.read_raw_angle(), 1500);  // RAW ANGLE is unaffected
}

TEST(As5600I2c, UnmappedAddressesAreNackedButStillMoveThePointer) {
  As5600 s;
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaW));
  EXPECT_FALSE(s.i2c_write(0x09));  // invalid word address: NACK, loaded anyway
  EXPECT_FALSE(s.i2c_write(0x77));  // write to 0x09: NACK, ignored
  EXPECT_FALSE(s.i2c_write(0x77));  // write to 0x0A: NACK, ignored
  EXPECT_TRUE(s.i2c_write(0x00));   // write to 0x0B (STATUS): mapped, ACKed, read-only so ignored
  s.i2c_stop();
  EXPECT_EQ(s.address_pointer(), 0x0C);
  EXPECT_EQ(s.status(), As5600::kStatusMd);
  // Reading unmapped addresses over the bus returns zeros.
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaW));
  EXPECT_FALSE(s.i2c_write(0x10));
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaR));
  EXPECT_EQ(s.i2c_read(), 0);
  EXPECT_EQ(s.i2c_read(), 0);
  s.i2c_stop();
}

TEST(As5600I2c, BurnCommandOverTheBusIsAcknowledged) {
  As5600 s;
  s.i2c_start();
  EXPECT_TRUE(s.i2c_write(kSlaW));
  EXPECT_TRUE(s.i2c_write(As5600::kBurn));
  EXPECT_TRUE(s.i2c_write(As5600::kBurnAngle));
  s.i2c_stop();
  EXPECT_EQ(s.burn_angle_commands(), 1);
  EXPECT_EQ(s.zmco(), 1);
}

TEST(As5600I2c, OtherSlaveAddressesAreIgnored) {
  // Another device's transaction must not touch this chip: NACK, no writes, SDA left high on reads.
  As5600 s;
  s.i2c_start();
  EXPECT_FALSE(s.i2c_write(0x40 << 1));
  EXPECT_FALSE(s.i2c_write(As5600::kZposLo));
  EXPECT_FALSE(s.i2c_write(0x55));
  s.i2c_stop();
  EXPECT_EQ(s.zpos(), 0);
  EXPECT_EQ(s.address_pointer(), 0);
  s.i2c_start();
  EXPECT_FALSE(s.i2c_write((0x40 << 1) | 1));
  EXPECT_EQ(s.i2c_read(), 0xFF);
  s.i2c_stop();
  // Outside any transaction too.
  EXPECT_EQ(s.i2c_read(), 0xFF);
  EXPECT_FALSE(s.i2c_write(0x12));
}

TEST(As5600I2c, MasterWritesDuringAReadAreNacked) {
  As5600 s;
  s.i2c_start();
  ASSERT_TRUE(s.i2c_write(kSlaR));
  EXPECT_FALSE(s.i2c_write(As5600::kZposLo));
  s.i2c_stop();
  EXPECT_EQ(s.zpos(), 0);
}

}  // namespace
}  // namespace hilbench::test
