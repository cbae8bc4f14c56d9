#pragma once
// Register-map model of the ams AS5600 12-bit magnetic rotary position sensor (datasheet v1-06, 2018-06),
// the AeroShield's angle sensor on I²C address 0x36 (docs/reference/aeroshield-mcu.md section 4).
//
// Two users: the protocol-level MCU emulation (direct register access), and later a TWI slave inside an
// AVR simulator (the i2c_* byte stream). Both see the same register map, so the model is byte-exact:
// register widths and masks, read-only and write-only registers, the address pointer and its special rule
// for the output registers, ACK/NACK as the datasheet describes them.
//
// The magnet angle is an input latched when set_magnet_angle() is called: the caller decides when the
// sensor samples. The output registers are a pure function of that latched angle and the configuration
// registers, so a new ZPOS/MPOS/MANG takes effect on the next read.
//
// Not modelled (CONF is stored bit-exactly but has no effect): the slow/fast digital filters and their
// settling time, the CONF HYST output hysteresis, the 10-LSB hysteresis at the 0/360° limit of a full-turn
// range, power modes, the watchdog, the analog/PWM OUT pin, the DIR pin (the caller passes the angle in the
// sensor's counting direction) and the OTP itself (BURN commands are accepted and counted, see below).
#include <cstdint>

namespace hilbench {

// What the AGC loop sees of the magnet: the STATUS bits and the AGC and MAGNITUDE readings.
struct As5600MagnetField {
  bool detected = true;            // STATUS MD: a magnet was detected
  bool too_weak = false;           // STATUS ML: AGC maximum gain overflow
  bool too_strong = false;         // STATUS MH: AGC minimum gain overflow
  std::uint8_t agc = 128;          // gain, 0..255 in 5 V operation (0..128 at 3.3 V); mid-range is the ideal airgap
  std::uint16_t magnitude = 2000;  // CORDIC magnitude, 12 bits (masked to 0x0FFF in the register)

  // The AeroShield as it should be: magnet present, AGC mid-range at 5 V.
  [[nodiscard]] static As5600MagnetField nominal();
  // Airgap too large: still detected, AGC pinned at maximum gain.
  [[nodiscard]] static As5600MagnetField weak();
  // Airgap too small: detected, AGC pinned at minimum gain.
  [[nodiscard]] static As5600MagnetField strong();
  // Magnet lost (fault injection): MD clear, ML set, AGC at maximum gain, no CORDIC magnitude.
  [[nodiscard]] static As5600MagnetField lost();
};

// How ANGLE is computed over a reduced range (ZPOS/MPOS/MANG programmed). The datasheet contradicts itself:
// page 21 says "the full resolution of the output is automatically scaled to the programmed angular range",
// pages 19 and 26 say the resolution is not scaled and the output has N = range/360° · 4096 distinct steps
// (180° → 2048). A full-turn range gives ANGLE = RAW ANGLE either way.
enum class As5600Scaling : std::uint8_t {
  // Scale the unquantised magnet angle: 4096 distinct codes over any range (270° → 0.0659° per code).
  continuous,
  // Scale the 12-bit RAW ANGLE: range/360° · 4096 distinct codes, ANGLE skips codes (270° → 0.0879° steps).
  raw_quantised,
};

class As5600 {
 public:
  static constexpr std::uint8_t kI2cAddress = 0x36;  // 7-bit; SLA+W = 0x6C, SLA+R = 0x6D

  // Register addresses. Multi-byte registers are big-endian: high byte (bits 11:8) first.
  static constexpr std::uint8_t kZmco = 0x00;         // R: BURN_ANGLE count, bits 1:0
  static constexpr std::uint8_t kZposHi = 0x01;       // R/W: ZPOS bits 11:8
  static constexpr std::uint8_t kZposLo = 0x02;       // R/W: ZPOS bits 7:0
  static constexpr std::uint8_t kMposHi = 0x03;       // R/W: MPOS bits 11:8
  static constexpr std::uint8_t kMposLo = 0x04;       // R/W: MPOS bits 7:0
  static constexpr std::uint8_t kMangHi = 0x05;       // R/W: MANG bits 11:8
  static constexpr std::uint8_t kMangLo = 0x06;       // R/W: MANG bits 7:0
  static constexpr std::uint8_t kConfHi = 0x07;       // R/W: WD (bit 5), FTH (4:2), SF (1:0)
  static constexpr std::uint8_t kConfLo = 0x08;       // R/W: PWMF (7:6), OUTS (5:4), HYST (3:2), PM (1:0)
  static constexpr std::uint8_t kStatus = 0x0B;       // R: MD | ML | MH
  static constexpr std::uint8_t kRawAngleHi = 0x0C;   // R
  static constexpr std::uint8_t kRawAngleLo = 0x0D;   // R
  static constexpr std::uint8_t kAngleHi = 0x0E;      // R
  static constexpr std::uint8_t kAngleLo = 0x0F;      // R
  static constexpr std::uint8_t kAgc = 0x1A;          // R
  static constexpr std::uint8_t kMagnitudeHi = 0x1B;  // R
  static constexpr std::uint8_t kMagnitudeLo = 0x1C;  // R
  static constexpr std::uint8_t kBurn = 0xFF;         // W: kBurnAngle or kBurnSetting

  static constexpr std::uint8_t kStatusMd = 0x20;  // magnet detected
  static constexpr std::uint8_t kStatusMl = 0x10;  // magnet too weak
  static constexpr std::uint8_t kStatusMh = 0x08;  // magnet too strong

  static constexpr std::uint8_t kBurnAngle = 0x80;    // burn ZPOS and MPOS (at most 3 times, needs MD = 1)
  static constexpr std::uint8_t kBurnSetting = 0x40;  // burn MANG and CONF

  // A fresh (never burnt) chip at power-up: all configuration zero (full turn), magnet nominal, angle 0.
  explicit As5600(As5600Scaling scaling = As5600Scaling::continuous);

  // --- inputs (the physical world) ---
  // Latches the magnet's mechanical angle, any finite value, wrapped to [0, 2π). Throws
  // std::invalid_argument for NaN or infinity (a diverged plant, not something a sensor can see).
  void set_magnet_angle(double radians);
  void set_magnet_field(const As5600MagnetField& field);
  [[nodiscard]] double magnet_angle() const { return angle_rad_; }  // latched, in [0, 2π)
  [[nodiscard]] const As5600MagnetField& magnet_field() const { return field_; }
  [[nodiscard]] As5600Scaling scaling() const { return scaling_; }

  // --- direct register access (no bus, the address pointer is untouched) ---
  // Unmapped and write-only addresses read 0. Writes to read-only or unmapped addresses are ignored;
  // writable registers keep only their implemented bits (ZPOS/MPOS/MANG high: 4 bits, CONF high: 6 bits).
  [[nodiscard]] std::uint8_t read_register(std::uint8_t address) const;
  void write_register(std::uint8_t address, std::uint8_t value);
  // True for the addresses the datasheet maps (these are ACKed on the bus; all others are NACKed).
  [[nodiscard]] static bool is_mapped(std::uint8_t address);

  [[nodiscard]] std::uint16_t read_raw_angle() const { return raw_angle_; }  // RAW ANGLE, 0..4095
  [[nodiscard]] std::uint16_t read_angle() const;                            // ANGLE, 0..4095
  [[nodiscard]] std::uint8_t status() const;                                 // STATUS
  [[nodiscard]] std::uint16_t zpos() const { return zpos_; }
  [[nodiscard]] std::uint16_t mpos() const { return mpos_; }
  [[nodiscard]] std::uint16_t mang() const { return mang_; }
  [[nodiscard]] std::uint16_t conf() const { return conf_; }
  [[nodiscard]] std::uint8_t zmco() const { return zmco_; }
  // The programmed output range in raw steps, 1..4096 (4096 = full turn). See read_angle() in the .cpp.
  [[nodiscard]] std::uint16_t range_steps() const;

  // --- I²C bus, as a TWI slave sees it ---
  // START or repeated START: the next byte written is the address byte (7-bit address << 1 | R/W).
  void i2c_start();
  // A byte from the master; returns the slave's ACK (true) or NACK (false).
  //  - address byte: ACK if it is 0x36 (either direction); another address NACKs and the chip stays off
  //    the bus until the next START;
  //  - first byte of a write transaction: the word address, loaded into the address pointer; NACKed if
  //    unmapped (the datasheet: the pointer is loaded anyway and a read or write cycle is still possible);
  //  - following bytes: written at the pointer, which then increments (wrapping 0xFF → 0x00); NACKed
  //    when the pointer is unmapped;
  //  - during a read transaction, or when not addressed: NACK, ignored.
  [[nodiscard]] bool i2c_write(std::uint8_t byte);
  // A byte to the master in a read transaction, from the register at the pointer; then the pointer moves:
  // ANGLE, RAW ANGLE and MAGNITUDE read from their high byte go high → low → back to high (so the pair can
  // be re-read without rewriting the pointer); everything else increments. When the chip is not addressed
  // for reading it does not drive SDA and the master sees 0xFF.
  [[nodiscard]] std::uint8_t i2c_read();
  // STOP: release the bus. The address pointer is kept for the next transaction.
  void i2c_stop();
  [[nodiscard]] std::uint8_t address_pointer() const { return pointer_; }

  // --- OTP burn commands (accepted, counted, never made permanent) ---
  // Writes of kBurnAngle / kBurnSetting to BURN. A BURN_ANGLE with the magnet detected also increments
  // ZMCO (up to 3), as the chip would; no register changes otherwise. A diagnostic can say the firmware
  // would have burnt the real sensor's OTP.
  [[nodiscard]] int burn_angle_commands() const { return burn_angle_commands_; }
  [[nodiscard]] int burn_setting_commands() const { return burn_setting_commands_; }

 private:
  enum class BusState : std::uint8_t { idle, address, word_address, writing, reading, not_addressed };

  As5600Scaling scaling_;
  double angle_rad_ = 0.0;
  double angle_steps_ = 0.0;  // latched angle in raw steps, unquantised, [0, 4096)
  std::uint16_t raw_angle_ = 0;
  As5600MagnetField field_ = As5600MagnetField::nominal();

  std::uint8_t zmco_ = 0;
  std::uint16_t zpos_ = 0, mpos_ = 0, mang_ = 0, conf_ = 0;
  // Which of MPOS and MANG defines the range: the one written last. MPOS = 0 is a legal stop position
  // (the AeroShield calibration produces it when the resting raw angle is 1707), so the register value
  // alone cannot say whether MPOS is programmed.
  enum class RangeSource : std::uint8_t { none, mpos, mang };
  RangeSource range_source_ = RangeSource::none;

  BusState bus_ = BusState::idle;
  std::uint8_t pointer_ = 0;
  bool pair_high_read_ = false;  // the last read was the high byte of ANGLE, RAW ANGLE or MAGNITUDE

  int burn_angle_commands_ = 0;
  int burn_setting_commands_ = 0;
};

}  // namespace hilbench
