#include "twi_line_trace.hpp"

namespace hilbench {

TwiLineTrace::TwiLineTrace(VcdWriter& vcd, const std::string& scope)
    : vcd_(vcd),
      sda_(vcd.add_wire(scope, "sda", 1, 1)),  // pulled up: high when idle
      scl_(vcd.add_wire(scope, "scl", 1, 1)),
      data_(vcd.add_wire(scope, "byte", 8)),
      ack_(vcd.add_wire(scope, "ack", 1)),
      address_(vcd.add_wire(scope, "address", 8)),
      reg_(vcd.add_wire(scope + ".as5600", "register", 8)),
      value_(vcd.add_wire(scope + ".as5600", "value", 16)) {}

void TwiLineTrace::start(std::int64_t t, std::int64_t p) {
  // After a byte SCL is low: SDA released first, then SCL, then the START itself (SDA falls), SCL low.
  vcd_.set(sda_, t, 1);
  vcd_.set(scl_, t + p / 8, 1);
  vcd_.set(sda_, t + p / 4, 0);
  vcd_.set(scl_, t + (3 * p) / 4, 0);
  expect_address_ = true;
  received_.clear();
}

void TwiLineTrace::byte(std::int64_t t, std::int64_t p, std::uint8_t value, bool ack) {
  // Eight data bits MSB first, then the ACK bit (low = acknowledged): SDA changes while SCL is low,
  // SCL is high in the middle of each period (where a receiver samples).
  for (int bit = 0; bit < 9; ++bit) {
    const std::int64_t b = t + bit * p;
    const std::uint64_t level = bit < 8 ? (value >> (7 - bit)) & 1u : (ack ? 0u : 1u);
    vcd_.set(sda_, b + p / 8, level);
    vcd_.set(scl_, b + (3 * p) / 8, 1);
    vcd_.set(scl_, b + (7 * p) / 8, 0);
  }
  vcd_.set(data_, t, value);
  vcd_.set(ack_, t + 8 * p, ack ? 1 : 0);
  if (expect_address_) {
    expect_address_ = false;
    reading_ = (value & 1u) != 0;
    vcd_.set(address_, t, value);
    return;
  }
  if (reading_) {
    received_.push_back(value);
  } else {
    vcd_.set(reg_, t + 9 * p, value);  // the register pointer the next read starts at
  }
}

void TwiLineTrace::stop(std::int64_t t, std::int64_t p) {
  vcd_.set(sda_, t + p / 8, 0);
  vcd_.set(scl_, t + p / 4, 1);
  vcd_.set(sda_, t + p, 1);
  if (reading_ && received_.size() >= 2) vcd_.set(value_, t + p, (std::uint64_t{received_[0]} << 8) | received_[1]);
  reading_ = false;
  received_.clear();
}

}  // namespace hilbench
