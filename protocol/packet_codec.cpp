#include "packet_codec.hpp"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace hilbench {

namespace {
// Error paths only: building the message allocates, which is fine once the call has failed anyway.
std::string field_label(const PacketLayout& layout, const FieldSpec& spec) {
  return layout.name() + "." + spec.name + " (" + std::string(field_type_name(spec.type)) + ")";
}

// Truncate toward zero, then two's complement to 64 bits; store_bits() keeps the field's low bits.
std::uint64_t integer_bits(double value, const PacketLayout& layout, const FieldSpec& spec) {
  const double t = std::trunc(value);
  // Both bounds are powers of two, exactly representable as doubles. NaN fails both comparisons.
  constexpr double two_63 = 9223372036854775808.0;
  constexpr double two_64 = 18446744073709551616.0;
  if (t >= 0.0 && t < two_64) return static_cast<std::uint64_t>(t);
  if (t < 0.0 && t >= -two_63) return static_cast<std::uint64_t>(static_cast<std::int64_t>(t));
  std::ostringstream text;
  text << value;
  throw std::out_of_range(field_label(layout, spec) + ": " + text.str() + " has no 64-bit integer value to wrap");
}

// double -> float with IEEE round-to-nearest semantics spelled out: a static_cast of a finite value
// outside the float range is undefined behaviour in C++, so the overflow cases are handled here.
float to_float(double value) {
  // Below FLT_MAX + half an ulp (2^103) the nearest float is FLT_MAX; from there on it is infinity.
  constexpr double overflow = static_cast<double>(FLT_MAX) + 0x1p103;
  if (std::isnan(value) || std::fabs(value) <= static_cast<double>(FLT_MAX)) return static_cast<float>(value);
  if (std::fabs(value) < overflow) return std::copysign(FLT_MAX, static_cast<float>(value));
  return std::copysign(HUGE_VALF, static_cast<float>(value));
}
}  // namespace

PacketBuffer::PacketBuffer(PacketLayout layout) : layout_(std::move(layout)), bytes_(layout_.size(), 0) {}

void PacketBuffer::assign(std::span<const std::uint8_t> packet) {
  if (packet.size() != bytes_.size()) {
    throw std::invalid_argument(layout_.name() + ": packet of " + std::to_string(packet.size()) +
                                " bytes, layout is " + std::to_string(bytes_.size()));
  }
  std::copy(packet.begin(), packet.end(), bytes_.begin());
}

void PacketBuffer::clear() { std::fill(bytes_.begin(), bytes_.end(), std::uint8_t{0}); }

// Byte-at-a-time shifts rather than memcpy + byteswap: independent of the host's byte order, no
// alignment assumptions, and compilers turn the loop into a single load/store where they can.
std::uint64_t PacketBuffer::load_bits(const FieldSpec& spec) const {
  const std::size_t n = field_size(spec.type);
  const std::uint8_t* p = bytes_.data() + spec.offset;
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = layout_.little_endian() ? n - 1 - i : i;  // most significant byte first
    bits = (bits << 8U) | p[at];
  }
  return bits;
}

void PacketBuffer::store_bits(const FieldSpec& spec, std::uint64_t bits) {
  const std::size_t n = field_size(spec.type);
  std::uint8_t* p = bytes_.data() + spec.offset;
  for (std::size_t i = 0; i < n; ++i) {  // i counts from the least significant byte
    const std::size_t at = layout_.little_endian() ? i : n - 1 - i;
    p[at] = static_cast<std::uint8_t>(bits >> (8U * i));
  }
}

void PacketBuffer::set_number(std::size_t field, double value) {
  const FieldSpec& spec = layout_.field(field);
  switch (spec.type) {
    case FieldType::f32:
      store_bits(spec, std::bit_cast<std::uint32_t>(to_float(value)));
      return;
    case FieldType::f64:
      store_bits(spec, std::bit_cast<std::uint64_t>(value));
      return;
    default:
      store_bits(spec, integer_bits(value, layout_, spec));
      return;
  }
}

void PacketBuffer::set_unsigned(std::size_t field, std::uint64_t value) { store_bits(layout_.field(field), value); }

void PacketBuffer::set_raw(std::size_t field, std::span<const std::uint8_t> bytes) {
  const FieldSpec& spec = layout_.field(field);
  if (bytes.size() != field_size(spec.type)) {
    throw std::invalid_argument(field_label(layout_, spec) + ": " + std::to_string(bytes.size()) +
                                " bytes given, field has " + std::to_string(field_size(spec.type)));
  }
  std::copy(bytes.begin(), bytes.end(), bytes_.begin() + static_cast<std::ptrdiff_t>(spec.offset));
}

double PacketBuffer::get_number(std::size_t field) const {
  const FieldSpec& spec = layout_.field(field);
  switch (spec.type) {
    case FieldType::f32:
      return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(load_bits(spec))));
    case FieldType::f64:
      return std::bit_cast<double>(load_bits(spec));
    case FieldType::i8:
    case FieldType::i16:
    case FieldType::i32:
      return static_cast<double>(get_signed(field));
    default:
      return static_cast<double>(load_bits(spec));
  }
}

std::uint64_t PacketBuffer::get_unsigned(std::size_t field) const { return load_bits(layout_.field(field)); }

std::int64_t PacketBuffer::get_signed(std::size_t field) const {
  const FieldSpec& spec = layout_.field(field);
  if (is_float(spec.type)) {
    throw std::invalid_argument(field_label(layout_, spec) + ": get_signed on a float field");
  }
  const std::uint64_t bits = load_bits(spec);
  if (!is_signed(spec.type)) return static_cast<std::int64_t>(bits);  // at most 32 bits: always fits
  // Move the field's sign bit to bit 63, then shift back: C++20 defines both as two's complement.
  const unsigned shift = 64U - 8U * static_cast<unsigned>(field_size(spec.type));
  return static_cast<std::int64_t>(bits << shift) >> shift;
}

std::span<const std::uint8_t> PacketBuffer::raw(std::size_t field) const {
  const FieldSpec& spec = layout_.field(field);
  return std::span<const std::uint8_t>(bytes_).subspan(spec.offset, field_size(spec.type));
}

nlohmann::json PacketBuffer::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < layout_.fields().size(); ++i) {
    const FieldSpec& spec = layout_.field(i);
    if (is_float(spec.type)) {
      const double v = get_number(i);
      if (std::isnan(v)) {
        out[spec.name] = "nan";
      } else if (std::isinf(v)) {
        out[spec.name] = v > 0 ? "inf" : "-inf";
      } else {
        out[spec.name] = v;
      }
    } else if (is_signed(spec.type)) {
      out[spec.name] = get_signed(i);
    } else {
      out[spec.name] = get_unsigned(i);
    }
  }
  return out;
}

}  // namespace hilbench
