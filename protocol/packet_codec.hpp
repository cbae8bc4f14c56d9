#pragma once
// One packet's bytes plus the layout that says what they mean. Built once (that is the only
// allocation); every set_* / get_* after that is a bounds check, a switch on the field type and a few
// shifts, so it is safe to call from the real-time loop. Fields are addressed by index: resolve names
// once with PacketLayout::index_of() outside the loop.
//
// All accessors honour the layout's byte order for every type, floats included. Out-of-range field
// indices throw std::out_of_range (a programming error, never a data condition).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "packet_layout.hpp"

namespace hilbench {

class PacketBuffer {
 public:
  // Zero-filled. The layout is copied, so the buffer stays valid when the ProtocolSpec it came from moves.
  explicit PacketBuffer(PacketLayout layout);

  [[nodiscard]] const PacketLayout& layout() const { return layout_; }
  [[nodiscard]] std::size_t size() const { return bytes_.size(); }
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return bytes_; }
  // Replaces the whole packet (e.g. one received from the wire). Throws std::invalid_argument unless
  // packet.size() == layout().size(); a partial packet is the transport's business, not the codec's.
  void assign(std::span<const std::uint8_t> packet);
  void clear();  // all bytes zero

  // --- encode ---
  // Integer fields: `value` is truncated toward zero, then reduced modulo 2^bits of the field
  // (two's complement for signed fields), i.e. what a C cast int64/uint64 -> narrower integer does:
  // 256.7 -> u8 0, -1 -> u8 255, 200 -> i8 -56. The truncated value must fit a 64-bit integer
  // ([-2^63, 2^64)); NaN, infinities and larger magnitudes throw std::out_of_range, because the C cast
  // they would imitate is undefined behaviour and a real MCU gives no meaningful answer to copy.
  // f32: rounded to the nearest float (IEEE); finite values beyond the float range become +-FLT_MAX or
  // +-inf exactly as IEEE 754 rounding gives; NaN stays a (quiet) NaN. f64: stored as is.
  void set_number(std::size_t field, double value);
  // Stores the low bits of `value` (wraps to the field width). On f32/f64 fields `value` is the
  // raw IEEE bit pattern, the inverse of get_unsigned().
  void set_unsigned(std::size_t field, std::uint64_t value);
  // Exact wire bytes (in wire order, no byte swapping), e.g. echoing a received float bit for bit,
  // NaN payload and signalling bit included. Throws std::invalid_argument unless the size equals the
  // field's size.
  void set_raw(std::size_t field, std::span<const std::uint8_t> bytes);

  // --- decode ---
  // The field's value as a double: exact for every integer type and for f64; f32 is widened. Widening
  // a signalling NaN may quiet it (x86 does), so use raw() or get_unsigned() to keep NaN bits.
  [[nodiscard]] double get_number(std::size_t field) const;
  // The field's bit pattern as an unsigned number of its width: the value of an unsigned field, the
  // two's complement pattern of a signed one (i8 -1 -> 255), the IEEE bits of a float (1.0f -> 0x3f800000).
  [[nodiscard]] std::uint64_t get_unsigned(std::size_t field) const;
  // The value of an integer field, sign-extended for i8..i32. Throws std::invalid_argument on f32/f64
  // fields (a float has no integer value to return without choosing a rounding; use get_number).
  [[nodiscard]] std::int64_t get_signed(std::size_t field) const;
  // The field's bytes in wire order; a view into this buffer, valid until it is destroyed.
  [[nodiscard]] std::span<const std::uint8_t> raw(std::size_t field) const;

  // {"field": number, ...} for logs and diagnostics (allocates; not for the hot path). nlohmann::json
  // sorts keys by name; iterate layout().fields() where wire order matters.
  // Non-finite floats become the strings "nan", "inf", "-inf", since JSON has no such numbers.
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  [[nodiscard]] std::uint64_t load_bits(const FieldSpec& spec) const;
  void store_bits(const FieldSpec& spec, std::uint64_t bits);

  PacketLayout layout_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace hilbench
