// Controller firmware for an Arduino Uno that plays the host of an AeroShield: its UART is wired to the
// AeroShield's (here: `hilbench serve`'s pty through `hilbench firmware --role controller --attach`).
// It waits for the device's banner and boot packet, then every 20 ms (an absolute millis() schedule)
// sends one 4-byte command and reads the 24-byte reply: a PID on the angle with the gravity feedforward
// of the identified model, the reference smoothed over 0.5 s, stepping 30° → 50° every 6 s and holding
// 50° after. Same gains as clients/python/examples/pid.py.
//
// The LED (D13) is on while the last step's error is within ±2°, a signal for the bench to read.
#include <Arduino.h>
#include <math.h>
#include <string.h>

namespace {

const unsigned long kBaud = 250000UL;
const unsigned long kPeriodMs = 20;
const float kTs = 0.02f;
const float kKp = 0.07f, kKi = 0.6f, kKd = 0.03f, kRefFilterS = 0.5f;
const float kSteps[] = {30.0f, 50.0f};
const unsigned long kStepMs = 6000;
const char kBanner[] = "--- MCU starting ---\r\n";
const unsigned long kReplyTimeoutMs = 50;

// Identified model (seed 003): thrust a·U² holds gravity b·(sin(θ+e) − sin e), U² = 3.7²·u/100.
const float kThrustA = 23.09f, kGravityB = 93.95f, kOffsetE = 0.1809f, kUmax = 3.7f;

struct __attribute__((packed)) Telemetry {
  unsigned long time;
  float output;
  float control;
  float potentiometer;
  unsigned long control_time;
  unsigned long dt;
};
static_assert(sizeof(Telemetry) == 24, "24-byte packet");

float integral = 0.0f, rate = 0.0f, shaped = 0.0f;
float y = 0.0f, previous_y = 0.0f;  // the latest angle from the device, and the one the last sample used
unsigned long next_ms = 0, start_ms = 0;

float feedforward(float reference_deg) {
  const float per_percent = kThrustA * kUmax * kUmax / 100.0f;
  const float theta = reference_deg * (float)M_PI / 180.0f;
  const float u = kGravityB * (sinf(theta + kOffsetE) - sinf(kOffsetE)) / per_percent;
  return u > 0.0f ? u : 0.0f;
}

// Bytes of a reply that came too late, still to arrive: the protocol has no framing, so they are
// counted and skipped before the next reply is read, which keeps the stream aligned.
size_t owed = 0;

// Reads exactly n bytes or gives up after the timeout (a late reply must not stall the loop; the rest
// of it is owed and skipped later).
bool read_exact(uint8_t* out, size_t n, unsigned long timeout_ms) {
  const unsigned long t0 = millis();
  size_t got = 0;
  while (got < n) {
    if (Serial.available() > 0) {
      const uint8_t b = static_cast<uint8_t>(Serial.read());
      if (owed > 0) {
        --owed;
        continue;
      }
      out[got++] = b;
    } else if (millis() - t0 > timeout_ms) {
      owed += n - got;
      return false;
    }
  }
  return true;
}

void wait_banner() {
  size_t matched = 0;
  const size_t len = sizeof kBanner - 1;
  while (matched < len) {
    if (Serial.available() <= 0) continue;
    const char c = static_cast<char>(Serial.read());
    matched = (c == kBanner[matched]) ? matched + 1 : (c == kBanner[0] ? 1 : 0);
  }
}

float step_reference(unsigned long now_ms) {
  const unsigned long k = (now_ms - start_ms) / kStepMs;
  const size_t n = sizeof kSteps / sizeof kSteps[0];
  return kSteps[k < n ? k : n - 1];
}

}  // namespace

void setup() {
  pinMode(LED_BUILTIN, OUTPUT);
  Serial.begin(kBaud);
  wait_banner();
  Telemetry boot;
  read_exact(reinterpret_cast<uint8_t*>(&boot), sizeof boot, 1000);
  y = boot.output;
  previous_y = boot.output;
  shaped = boot.output;
  start_ms = millis();
  next_ms = start_ms;
}

void loop() {
  while (static_cast<long>(millis() - next_ms) < 0) {
  }
  next_ms += kPeriodMs;
  const float reference = step_reference(millis());
  shaped += kTs / (kTs + kRefFilterS) * (reference - shaped);
  const float error = shaped - y;
  rate = (y - previous_y) / kTs;
  previous_y = y;
  const float unclamped = feedforward(shaped) + kKp * error + integral - kKd * rate;
  const float u = unclamped > 100.0f ? 100.0f : (unclamped < 0.0f ? 0.0f : unclamped);
  const bool pushing_further = (unclamped > 100.0f && error > 0.0f) || (unclamped < 0.0f && error < 0.0f);
  if (!pushing_further) integral += kKi * error * kTs;

  Serial.write(reinterpret_cast<const uint8_t*>(&u), sizeof u);
  Telemetry reply;
  if (read_exact(reinterpret_cast<uint8_t*>(&reply), sizeof reply, kReplyTimeoutMs) && isfinite(reply.output)) {
    y = reply.output;
  }
  digitalWrite(LED_BUILTIN, fabsf(reference - y) <= 2.0f ? HIGH : LOW);
}
