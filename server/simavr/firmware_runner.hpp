#pragma once
// `hilbench firmware`: one AVR in simavr running an unmodified .elf/.hex, its UART0 bridged to a serial
// transport (a new pty, or an existing tty), and for the device role its pins wired to the plant.
//
// Time: simavr's cycle counter is the clock. The plant is advanced to the simulated instant of every
// actuator change and sensor read. Real clock: the simulation is paced to CLOCK_MONOTONIC (simulated time
// never runs ahead of the wall), host bytes enter the UART at the simulated instant they were read.
// Lockstep: no waiting; like `hilbench serve --clock lockstep`, host byte-group k (k = 1, 2, ... of
// --group bytes) is taken to start k·ts after the firmware's first UART output since reset, and the
// simulation runs freely up to the start of the next group not yet received, then waits for the host.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "device/device_options.hpp"  // ClockMode

namespace hilbench {

enum class FirmwareRole { device, controller };

struct FirmwareRunOptions {
  std::filesystem::path image;
  bool elf = true;
  std::string mcu = "atmega328p";
  std::uint32_t frequency_hz = 16'000'000;
  FirmwareRole role = FirmwareRole::device;
  std::string plant = "aeroshield";
  std::string link;    // a new pty with this symlink ...
  std::string attach;  // ... or an existing tty
  std::string rfc2217;  // ... or one RFC 2217 client at HOST:PORT (role device)
  long baud = 250000;  // termios speed of our end of the pty/tty (the firmware sets its own UART speed)
  ClockMode clock = ClockMode::real;
  double ts_s = 0.02;            // lockstep: host period
  std::size_t group_bytes = 4;   // lockstep: bytes per host command
  double bootloader_ms = 400.0;  // reset → the firmware's first instruction (Uno's optiboot wait)
  double uart_timeout_s = 10.0;  // watchdog: simulated seconds from reset to the firmware's first UART byte
  std::optional<double> potentiometer_percent;  // device role; default: the protocol file's
  std::optional<double> stop_after_s;           // stop after this much simulated time (benchmarks)
  bool reset_on_open = true;     // device role on a pty: a host opening the port resets the AVR (DTR)
  // Role controller: the emulated device in this process on simavr's clock (no tty; lockstep allowed).
  bool in_process = false;
  double device_boot_ms = 2000.0;  // its boot, as `serve --boot-ms`
  std::uint64_t seed = 1;          // its random draws, as `serve --seed`
  std::filesystem::path record;    // its packet record, as `serve --record`
  // Debugging (gdb_stub.hpp, firmware_trace.hpp).
  std::string gdb;                 // "PORT" or "HOST:PORT" of simavr's GDB stub; "" = none
  bool gdb_wait = false;           // start halted until a debugger continues
  std::string vcd;                 // VCD trace file; "" = none
  std::string vcd_signals;         // its signal groups; "" = all this role has
};

// Runs until SIGINT/SIGTERM (or stop_after_s): prints the ready line, then the stopped line. Throws
// ConfigError for bad input (file, MCU, options) and std::runtime_error for a crash or the watchdog.
int run_firmware(const FirmwareRunOptions& options);

}  // namespace hilbench
