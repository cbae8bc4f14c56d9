// AeroShield MCU sketch for an Arduino Uno (ATmega328P, 16 MHz), written from
// docs/reference/aeroshield-mcu.md section 2: the device's own firmware, the same image that would be
// flashed on the board. It reads the AS5600 over I²C (Wire), drives the propeller motor with PWM on D5,
// reads the potentiometer on A3 and speaks the 4-byte command / 24-byte telemetry protocol.
//
// Build knobs (compile definitions, defaults are the device's):
//   AEROSHIELD_BAUD      UART speed (250000; the seed also measured a 115200 build)
//   AEROSHIELD_SATURATE  1: clamp the command to 0..100 % and turn NaN/Inf into 0 (the seed's eq. 1-3);
//                        0: byte(u * 2.55) straight from the float, as the published sketch does
#include <Arduino.h>
#include <Wire.h>
#include <string.h>

#ifndef AEROSHIELD_BAUD
#define AEROSHIELD_BAUD 250000UL
#endif
#ifndef AEROSHIELD_SATURATE
#define AEROSHIELD_SATURATE 1
#endif

namespace {

const uint8_t kMotorPin = 5;      // D5: Timer0 OC0B
const uint8_t kPotPin = A3;
const uint8_t kAs5600Address = 0x36;
const uint8_t kRegZpos = 0x01;    // ZPOS high byte; the low byte follows (auto-increment)
const uint8_t kRegMpos = 0x03;
const uint8_t kRegRawAngle = 0x0C;
const uint8_t kRegAngle = 0x0E;

// The support library's range: 60° below and 210° above the resting angle, each rounded to whole raw
// steps (4096 per turn): 683 and 2389, 3072 steps = 270° spread over the 4096 ANGLE codes.
const int kBelowSteps = (60L * 4096L + 180L) / 360L;
const int kAboveSteps = (210L * 4096L + 180L) / 360L;
// Degrees per ANGLE code, 360 · 3072 / 4096² = 135/2048: exact in binary, so the float result is exact.
const float kDegreesPerCode = 360.0f * 3072.0f / (4096.0f * 4096.0f);

const char kBanner[] = "--- MCU starting ---";

struct __attribute__((packed)) Telemetry {
  unsigned long time;          // micros() at the top of the loop iteration that found the command
  float output;                // angle from the boot angle, degrees
  uint8_t control[4];          // the four command bytes, echoed exactly as received
  float potentiometer;         // ADC(A3) · 100 / 1024
  unsigned long control_time;  // micros() right after the motor write
  unsigned long dt;            // time − previous packet's time (0 in the boot packet)
};
static_assert(sizeof(Telemetry) == 24, "the wire format is 24 bytes");

uint16_t angle_at_boot = 0;
unsigned long previous_time = 0;
unsigned long led_toggled_ms = 0;

// One 12-bit register pair (high byte first). A failed read leaves Wire.read() at -1 for each byte, so
// the result is 0xFFFF & 0x0FFF = 4095, as on the board.
uint16_t read12(uint8_t reg) {
  Wire.beginTransmission(kAs5600Address);
  Wire.write(reg);
  Wire.endTransmission();
  Wire.requestFrom(kAs5600Address, static_cast<uint8_t>(2));
  const int high = Wire.read();
  const int low = Wire.read();
  return static_cast<uint16_t>(((high << 8) | low) & 0x0FFF);
}

void write12(uint8_t reg, int value) {
  const uint16_t v = static_cast<uint16_t>(value) & 0x0FFF;
  Wire.beginTransmission(kAs5600Address);
  Wire.write(reg);
  Wire.write(static_cast<uint8_t>(v >> 8));
  Wire.write(static_cast<uint8_t>(v & 0xFF));
  Wire.endTransmission();
}

// Calibration with the pendulum hanging at rest: the range is programmed around the current raw angle,
// with the two 200 ms waits of the support library, and the ANGLE then is the zero of every reading.
void calibrate() {
  const int raw = read12(kRegRawAngle);
  write12(kRegZpos, raw - kBelowSteps);
  delay(200);
  write12(kRegMpos, raw + kAboveSteps);
  delay(200);
  angle_at_boot = read12(kRegAngle);
}

uint8_t percent_to_pwm(float u) {
#if AEROSHIELD_SATURATE
  if (!(u == u) || u > 1e30f || u < -1e30f) return 0;  // NaN and ±Inf: motor off
  if (u < 0.0f) u = 0.0f;
  if (u > 100.0f) u = 100.0f;
#endif
  return static_cast<uint8_t>(static_cast<unsigned long>(u * 2.55f));
}

void measure(unsigned long time, const uint8_t* command, bool boot_packet) {
  Telemetry p;
  float u;
  memcpy(&u, command, sizeof u);
  analogWrite(kMotorPin, percent_to_pwm(u));
  p.control_time = micros();
  const uint16_t angle = read12(kRegAngle);
  p.output = static_cast<float>(static_cast<int>(angle) - static_cast<int>(angle_at_boot)) * kDegreesPerCode;
  p.potentiometer = static_cast<float>(analogRead(kPotPin)) * 100.0f / 1024.0f;
  p.time = time;
  memcpy(p.control, command, sizeof p.control);
  p.dt = boot_packet ? 0UL : time - previous_time;
  previous_time = time;
  Serial.write(reinterpret_cast<const uint8_t*>(&p), sizeof p);
}

}  // namespace

void setup() {
  pinMode(LED_BUILTIN, OUTPUT);
  Wire.begin();
  calibrate();
  // Three short beeps: the lowest PWM for 200 ms, then off for 200 ms.
  for (int i = 0; i < 3; ++i) {
    analogWrite(kMotorPin, 1);
    delay(200);
    analogWrite(kMotorPin, 0);
    delay(200);
  }
  Serial.begin(AEROSHIELD_BAUD);
  while (Serial.available() > 0) Serial.read();  // junk received while booting
  Serial.print(kBanner);
  Serial.print("\r\n");
  const uint8_t zero[4] = {0, 0, 0, 0};
  measure(micros(), zero, true);
  led_toggled_ms = millis();
}

void loop() {
  const unsigned long now = micros();
  if (Serial.available() >= 4) {
    uint8_t command[4];
    for (uint8_t i = 0; i < 4; ++i) command[i] = static_cast<uint8_t>(Serial.read());
    measure(now, command, false);
  }
  if (millis() - led_toggled_ms >= 2000UL) {
    led_toggled_ms += 2000UL;
    digitalWrite(LED_BUILTIN, !digitalRead(LED_BUILTIN));
  }
}
