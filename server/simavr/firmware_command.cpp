// hilbench firmware: run an unmodified AVR .elf/.hex in simavr, its UART0 on a pty (or a tty), and for
// the device role its I2C bus and pins wired to the plant. Built only with libsimavr-dev
// (server/firmware/CMakeLists.txt).
#include <iostream>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "simavr/firmware_runner.hpp"

namespace hilbench {
namespace {

FirmwareRunOptions parse_firmware_options(const cli::ParsedOptions& o) {
  FirmwareRunOptions f;
  if (o.has("elf") == o.has("hex")) throw cli::UsageError("hilbench firmware: give the image as --elf FILE or --hex FILE (one of them)");
  f.elf = o.has("elf");
  f.image = f.elf ? o.get("elf") : o.get("hex");
  f.mcu = o.get("mcu");
  const long long freq = o.get_integer("freq");
  if (freq < 1000 || freq > 100'000'000) throw cli::UsageError("hilbench firmware: --freq: expected 1000..100000000 Hz, got " + o.get("freq"));
  f.frequency_hz = static_cast<std::uint32_t>(freq);
  const std::string role = o.get("role");
  if (role == "device") {
    f.role = FirmwareRole::device;
  } else if (role == "controller") {
    f.role = FirmwareRole::controller;
  } else {
    throw cli::UsageError("hilbench firmware: --role: expected device or controller, got '" + role + "'");
  }
  f.plant = o.get("plant");
  if ((o.has("link") ? 1 : 0) + (o.has("attach") ? 1 : 0) + (o.has("rfc2217") ? 1 : 0) > 1) {
    throw cli::UsageError("hilbench firmware: --link, --attach and --rfc2217 are alternatives; give one");
  }
  if (auto v = o.find("attach")) f.attach = *v;
  if (auto v = o.find("rfc2217")) {
    // A remote host in front of the board's MCU; a controller firmware is itself the host.
    if (f.role != FirmwareRole::device) throw cli::UsageError("hilbench firmware: --rfc2217 serves the board's port: it needs --role device");
    f.rfc2217 = *v;
  }
  f.link = o.has("link") ? o.get("link") : "./" + (f.role == FirmwareRole::device ? f.plant : std::string("controller")) + ".tty";
  const std::string clock = o.get("clock");
  if (clock == "real") {
    f.clock = ClockMode::real;
  } else if (clock == "lockstep") {
    f.clock = ClockMode::lockstep;
  } else {
    throw cli::UsageError("hilbench firmware: --clock: expected real or lockstep, got '" + clock + "'");
  }
  f.in_process = o.has("in-process");
  if (f.in_process) {
    if (f.role != FirmwareRole::controller) throw cli::UsageError("hilbench firmware: --in-process is for --role controller (the device it talks to)");
    if (o.has("link") || o.has("attach") || o.has("rfc2217")) throw cli::UsageError("hilbench firmware: --in-process has no tty: drop --link/--attach/--rfc2217");
  }
  for (const char* key : {"boot-ms", "seed", "record"}) {
    if (o.has(key) && !f.in_process) throw cli::UsageError(std::string("hilbench firmware: --") + key + " sets the in-process device: give --in-process");
  }
  f.device_boot_ms = o.get_double("boot-ms");
  if (f.device_boot_ms < 0 || f.device_boot_ms > 60'000) throw cli::UsageError("hilbench firmware: --boot-ms: expected 0..60000");
  const long long seed = o.get_integer("seed");
  if (seed < 0) throw cli::UsageError("hilbench firmware: --seed must be >= 0");
  f.seed = static_cast<std::uint64_t>(seed);
  if (auto v = o.find("record")) f.record = *v;
  if (f.role == FirmwareRole::controller && f.clock == ClockMode::lockstep && !f.in_process) {
    // The controller's own millis() schedule is the clock of that loop; lockstep needs the device's
    // reply times in simulated time, which a pty to another process does not carry: the device must be
    // in this process, on simavr's clock.
    throw cli::UsageError("hilbench firmware: --role controller with --clock lockstep needs --in-process (a device on another tty has its own clock)");
  }
  f.ts_s = o.get_double("ts");
  if (!(f.ts_s > 0)) throw cli::UsageError("hilbench firmware: --ts must be > 0 seconds");
  const long long group = o.get_integer("group");
  if (group < 1 || group > 4096) throw cli::UsageError("hilbench firmware: --group: expected 1..4096 bytes");
  f.group_bytes = static_cast<std::size_t>(group);
  f.bootloader_ms = o.get_double("bootloader-ms");
  if (f.bootloader_ms < 0 || f.bootloader_ms > 60'000) throw cli::UsageError("hilbench firmware: --bootloader-ms: expected 0..60000");
  f.uart_timeout_s = o.get_double("uart-timeout");
  if (!(f.uart_timeout_s > 0)) throw cli::UsageError("hilbench firmware: --uart-timeout must be > 0 simulated seconds");
  if (o.has("pot")) {
    const double pot = o.get_double("pot");
    if (pot < 0 || pot > 100) throw cli::UsageError("hilbench firmware: --pot: expected 0..100 %");
    f.potentiometer_percent = pot;
  }
  if (o.has("stop-after")) {
    const double s = o.get_double("stop-after");
    if (!(s > 0)) throw cli::UsageError("hilbench firmware: --stop-after must be > 0 simulated seconds");
    f.stop_after_s = s;
  }
  f.reset_on_open = !o.has("no-reset-on-open");
  if (auto v = o.find("gdb")) {
    if (v->empty()) throw cli::UsageError("hilbench firmware: --gdb: expected PORT or HOST:PORT (0: a free port)");
    f.gdb = *v;
  }
  f.gdb_wait = o.has("gdb-wait");
  if (f.gdb_wait && f.gdb.empty()) throw cli::UsageError("hilbench firmware: --gdb-wait halts the MCU for a debugger: give --gdb PORT too");
  if (auto v = o.find("vcd")) f.vcd = *v;
  if (auto v = o.find("vcd-signals")) f.vcd_signals = *v;
  if (!f.vcd_signals.empty() && f.vcd.empty()) throw cli::UsageError("hilbench firmware: --vcd-signals chooses what --vcd FILE traces: give --vcd too");
  return f;
}

int run_firmware_command(const cli::ParsedOptions& options) { return run_firmware(parse_firmware_options(options)); }

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "firmware",
    .summary = "run unmodified AVR firmware (.elf/.hex) in simavr, wired to the plant",
    .required = {"elf"},
    .alternatives = {{"elf", "hex"}, {"link", "attach", "rfc2217", "in-process"}},
    .description =
        "Runs the image in simavr with UART0 bridged to a new pty (--link) or an existing tty (--attach).\n"
        "Role device: the firmware is the board's MCU; an AS5600 answers on the TWI bus at 0x36, D5's\n"
        "Timer0 PWM drives the plant's motor, A3 reads the potentiometer, and a host opening the pty resets\n"
        "the AVR as the Uno's DTR line does. Role controller: the firmware plays the host; point --attach at\n"
        "a running `hilbench serve` link, or give --in-process: the emulated device (--plant) then runs in\n"
        "this process on simavr's clock, which also allows --clock lockstep (both boards as fast as simavr).\n"
        "simavr's cycle counter is the clock: paced to the wall (real) or as fast as possible (lockstep:\n"
        "host byte group k starts k*ts after the firmware's first UART byte).\n"
        "Prints 'ready <link> -> <slave> (...)', and 'stopped {json}' at SIGINT/SIGTERM. A firmware that\n"
        "sends nothing within --uart-timeout simulated seconds of reset is an error (exit 1).\n"
        "--gdb: avr-gdb's `target remote 127.0.0.1:PORT` (simavr's stub). Halted in lockstep, the plant waits\n"
        "too; in real clock it moves on, as a rig does around a halted chip (the watchdog does not count it).\n"
        "--vcd: one VCD of the MCU's UART0, TWI, PWM, ADC and the plant (real variables) on simavr's clock.",
    .options = {{"elf", "FILE", "AVR ELF image (as avr-gcc links it)", ""},
                {"hex", "FILE", "Intel HEX image (as flashed with avrdude)", ""},
                {"mcu", "NAME", "simavr MCU name", "atmega328p"},
                {"freq", "HZ", "CPU clock", "16000000"},
                {"role", "ROLE", "device (the board's MCU) or controller (plays the host)", "device"},
                {"plant", "NAME", "plant preset or JSON (role device, or the in-process device)", "aeroshield"},
                {"link", "PATH", "symlink to the new pty's slave (default ./<plant>.tty, ./controller.tty)", ""},
                {"attach", "TTY", "use an existing serial device (e.g. a `hilbench serve` link) instead of a pty", ""},
                {"rfc2217", "HOST:PORT", "role device: serve the board's port to one RFC 2217 client (pyserial rfc2217://)", ""},
                {"clock", "MODE", "real or lockstep", "real"},
                {"ts", "S", "lockstep: host period", "0.02"},
                {"group", "BYTES", "lockstep: bytes per host command", "4"},
                {"bootloader-ms", "MS", "reset -> first instruction (the Uno bootloader's wait)", "400"},
                {"uart-timeout", "S", "watchdog: simulated seconds from reset to the first UART byte", "10"},
                {"pot", "PCT", "potentiometer knob 0..100 % (default: the protocol file's)", ""},
                {"stop-after", "S", "stop after this many simulated seconds", ""},
                {"no-reset-on-open", "", "a host opening the pty does not reset the AVR", ""},
                {"in-process", "", "role controller: the emulated device in this process, on simavr's clock (no tty)", ""},
                {"boot-ms", "MS", "the in-process device's boot, as serve --boot-ms", "2000"},
                {"seed", "N", "the in-process device's random draws, as serve --seed", "1"},
                {"record", "FILE.csv", "the in-process device's packet record, as serve --record", ""},
                {"gdb", "PORT", "simavr's GDB stub for avr-gdb on 127.0.0.1:PORT (or HOST:PORT; 0: a free port, named in the ready line)", ""},
                {"gdb-wait", "", "with --gdb: the MCU starts halted until a debugger attaches and continues", ""},
                {"vcd", "FILE.vcd", "trace pins, buses and the plant on simulated time (GTKWave; docs/firmware.md)", ""},
                {"vcd-signals", "LIST", "groups in --vcd: device role uart,twi,pwm,adc,plant; controller uart (+i2c,plant with --in-process)", ""}},
    .run = run_firmware_command,
});

}  // namespace
}  // namespace hilbench
