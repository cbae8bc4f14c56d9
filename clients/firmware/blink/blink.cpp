// The Arduino "Blink": a firmware that never opens its UART. `hilbench firmware` must notice (its
// watchdog on simulated time) instead of waiting for a banner forever; the bad-input tests use it.
#include <Arduino.h>

void setup() { pinMode(LED_BUILTIN, OUTPUT); }

void loop() {
  digitalWrite(LED_BUILTIN, HIGH);
  delay(500);
  digitalWrite(LED_BUILTIN, LOW);
  delay(500);
}
