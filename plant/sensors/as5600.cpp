#include "as5600.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hilbench {

namespace {

constexpr double kStepsPerTurn = 4096.0;
constexpr std::uint16_t kMask12 = 0x0FFF;

constexpr std::uint8_t high_byte(std::uint16_t v) { return static_cast<std::uint8_t>((v >> 8) & 0x0F); }
constexpr std::uint8_t low_byte(std::uint16_t v) { return static_cast<std::uint8_t>(v & 0xFF); }
constexpr std::uint16_t with_high(std::uint16_t v, std::uint8_t hi) {
  return static_cast<std::uint16_t>(((hi & 0x0F) << 8) | (v & 0x00FF));
}
constexpr std::uint16_t with_low(std::uint16_t v, std::uint8_t lo) {
  return static_cast<std::uint16_t>((v & 0x0F00) | lo);
}

// The output registers whose pointer goes high → low → high (datasheet "Automatic Increment of the Address
// Pointer for ANGLE, RAW ANGLE and MAGNITUDE Registers").
bool is_pair_high(std::uint8_t a) {
  return a == As5600::kRawAngleHi || a == As5600::kAngleHi || a == As5600::kMagnitudeHi;
}

}  // namespace

As5600MagnetField As5600MagnetField::nominal() { return {}; }

As5600MagnetField As5600MagnetField::weak() {
  As5600MagnetField f;
  f.too_weak = true;
  f.agc = 255;
  f.magnitude = 600;
  return f;
}

As5600MagnetField As5600MagnetField::strong() {
  As5600MagnetField f;
  f.too_strong = true;
  f.agc = 0;
  f.magnitude = 3800;
  return f;
}

As5600MagnetField As5600MagnetField::lost() {
  As5600MagnetField f;
  f.detected = false;
  f.too_weak = true;
  f.agc = 255;
  f.magnitude = 0;
  return f;
}

As5600::As5600(As5600Scaling scaling) : scaling_(scaling) {}

void As5600::set_magnet_angle(double radians) {
  if (!std::isfinite(radians)) throw std::invalid_argument("AS5600: magnet angle is not finite");
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(radians, two_pi);
  if (a < 0.0) a += two_pi;
  double steps = a / two_pi * kStepsPerTurn;
  // A tiny negative angle wraps to 2π - ε, which can round up to exactly one full turn: that is angle 0.
  if (steps >= kStepsPerTurn) {
    steps = 0.0;
    a = 0.0;
  }
  angle_rad_ = a;
  angle_steps_ = steps;
  // RAW ANGLE = floor(angle / 2π · 4096) mod 4096.
  raw_angle_ = static_cast<std::uint16_t>(static_cast<int>(std::floor(steps)) & kMask12);
}

void As5600::set_magnet_field(const As5600MagnetField& field) { field_ = field; }

std::uint8_t As5600::status() const {
  std::uint8_t s = 0;
  if (field_.detected) s |= kStatusMd;
  if (field_.too_weak) s |= kStatusMl;
  if (field_.too_strong) s |= kStatusMh;
  return s;
}

std::uint16_t As5600::range_steps() const {
  std::uint16_t r = 0;
  switch (range_source_) {
    case RangeSource::none:
      break;
    case RangeSource::mpos:
      r = static_cast<std::uint16_t>((mpos_ - zpos_) & kMask12);
      break;
    case RangeSource::mang:
      r = mang_;
      break;
  }
  // Zero (nothing programmed, MPOS = ZPOS, or MANG = 0) means the default full turn. The datasheet
  // requires ranges above 18° (205 steps); smaller ones are scaled all the same, the chip's behaviour
  // there is unspecified.
  return r == 0 ? static_cast<std::uint16_t>(4096) : r;
}

// ANGLE: the angle from ZPOS, scaled so the programmed range spans 0..4095:
//   d = (angle - ZPOS) mod 4096 (raw steps), ANGLE = floor(d · 4096 / range) for d < range.
// With the continuous scaling d is the unquantised angle, with raw_quantised it is RAW ANGLE - ZPOS.
// Beyond the range (the dead zone from MPOS round to ZPOS + 4096) the output saturates. The datasheet
// (Figure 28, page 25) puts the discontinuity in the middle of the dead zone: "reducing the maximum angular
// range pushes the discontinuity points to the edges, away from 0 and θmax by λ = (360 − θmax)/2". So the
// first half of the dead zone (nearer MPOS) reads 4095 and the second half (nearer ZPOS) reads 0; the exact
// midpoint reads 0 (our choice; the datasheet does not resolve it).
std::uint16_t As5600::read_angle() const {
  const double from_zero = scaling_ == As5600Scaling::continuous ? angle_steps_ : static_cast<double>(raw_angle_);
  double d = from_zero - static_cast<double>(zpos_);
  if (d < 0.0) d += kStepsPerTurn;
  if (d >= kStepsPerTurn) d = std::nextafter(kStepsPerTurn, 0.0);  // rounding guard, d is in [0, 4096)
  const double range = range_steps();
  if (d < range) {
    const double scaled = std::floor(d * kStepsPerTurn / range);
    return static_cast<std::uint16_t>(std::min(scaled, kStepsPerTurn - 1.0));
  }
  const double dead_zone = kStepsPerTurn - range;
  return (d - range) < dead_zone / 2.0 ? static_cast<std::uint16_t>(4095) : static_cast<std::uint16_t>(0);
}

bool As5600::is_mapped(std::uint8_t a) {
  return a <= kConfLo || (a >= kStatus && a <= kAngleLo) || (a >= kAgc && a <= kMagnitudeLo) || a == kBurn;
}

std::uint8_t As5600::read_register(std::uint8_t a) const {
  switch (a) {
    case kZmco: return zmco_;
    case kZposHi: return high_byte(zpos_);
    case kZposLo: return low_byte(zpos_);
    case kMposHi: return high_byte(mpos_);
    case kMposLo: return low_byte(mpos_);
    case kMangHi: return high_byte(mang_);
    case kMangLo: return low_byte(mang_);
    case kConfHi: return static_cast<std::uint8_t>((conf_ >> 8) & 0x3F);
    case kConfLo: return low_byte(conf_);
    case kStatus: return status();
    case kRawAngleHi: return high_byte(raw_angle_);
    case kRawAngleLo: return low_byte(raw_angle_);
    case kAngleHi: return high_byte(read_angle());
    case kAngleLo: return low_byte(read_angle());
    case kAgc: return field_.agc;
    case kMagnitudeHi: return high_byte(field_.magnitude);
    case kMagnitudeLo: return low_byte(field_.magnitude);
    default: return 0;  // unmapped ("the AS5600 returns all zeros") and the write-only BURN
  }
}

void As5600::write_register(std::uint8_t a, std::uint8_t v) {
  switch (a) {
    case kZposHi: zpos_ = with_high(zpos_, v); break;
    case kZposLo: zpos_ = with_low(zpos_, v); break;
    case kMposHi:
      mpos_ = with_high(mpos_, v);
      range_source_ = RangeSource::mpos;
      break;
    case kMposLo:
      mpos_ = with_low(mpos_, v);
      range_source_ = RangeSource::mpos;
      break;
    case kMangHi:
      mang_ = with_high(mang_, v);
      range_source_ = RangeSource::mang;
      break;
    case kMangLo:
      mang_ = with_low(mang_, v);
      range_source_ = RangeSource::mang;
      break;
    case kConfHi: conf_ = static_cast<std::uint16_t>(((v & 0x3F) << 8) | (conf_ & 0x00FF)); break;
    case kConfLo: conf_ = static_cast<std::uint16_t>((conf_ & 0x3F00) | v); break;
    case kBurn:
      if (v == kBurnAngle) {
        ++burn_angle_commands_;
        // The chip executes BURN_ANGLE only with the magnet detected, at most three times (ZMCO).
        if (field_.detected && zmco_ < 3) ++zmco_;
      } else if (v == kBurnSetting) {
        ++burn_setting_commands_;
      }
      break;
    default: break;  // read-only (ZMCO, outputs, status) and unmapped addresses: ignored
  }
}

void As5600::i2c_start() { bus_ = BusState::address; }

bool As5600::i2c_write(std::uint8_t byte) {
  switch (bus_) {
    case BusState::address:
      if ((byte >> 1) != kI2cAddress) {
        bus_ = BusState::not_addressed;
        return false;
      }
      bus_ = (byte & 0x01) ? BusState::reading : BusState::word_address;
      return true;
    case BusState::word_address:
      pointer_ = byte;
      pair_high_read_ = false;
      bus_ = BusState::writing;
      return is_mapped(byte);
    case BusState::writing: {
      const bool ack = is_mapped(pointer_);
      write_register(pointer_, byte);
      ++pointer_;  // uint8_t: wraps 0xFF → 0x00 ("page write ... including address overflow")
      pair_high_read_ = false;
      return ack;
    }
    case BusState::reading:
    case BusState::idle:
    case BusState::not_addressed:
      return false;
  }
  return false;
}

std::uint8_t As5600::i2c_read() {
  if (bus_ != BusState::reading) return 0xFF;  // SDA not driven: the pull-ups read as ones
  const std::uint8_t value = read_register(pointer_);
  // Datasheet: these output registers "suppress the automatic increment of the address pointer on reads, so
  // a re-read of these registers requires no I²C write command to reload the address pointer. This special
  // treatment of the pointer is effective only if the address pointer is set to the high byte of the
  // register." Read as: a read of the high byte moves to the low byte, and a read of the low byte that
  // directly follows its high byte moves back to the high byte. Starting at a low byte increments normally.
  if (is_pair_high(pointer_)) {
    ++pointer_;
    pair_high_read_ = true;
  } else if (pair_high_read_ && is_pair_high(static_cast<std::uint8_t>(pointer_ - 1))) {
    --pointer_;
    pair_high_read_ = false;
  } else {
    ++pointer_;
    pair_high_read_ = false;
  }
  return value;
}

void As5600::i2c_stop() { bus_ = BusState::idle; }

}  // namespace hilbench
