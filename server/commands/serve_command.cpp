// hilbench serve: be the device. A pty (or tty, or TCP) speaks the MCU's exact protocol, in real time
// or in lockstep with the host.
#include <iostream>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "serve/serve_session.hpp"

namespace hilbench {
namespace {

ServeOptions parse_serve_options(const cli::ParsedOptions& o) {
  ServeOptions s;
  s.plant = o.get("plant");
  if (auto v = o.find("link")) s.link = *v;
  if (auto v = o.find("attach")) s.attach = *v;
  if (auto v = o.find("tcp")) s.tcp = *v;
  if (auto v = o.find("rfc2217")) s.rfc2217 = *v;
  const int transports = (o.has("link") ? 1 : 0) + (o.has("attach") ? 1 : 0) + (o.has("tcp") ? 1 : 0) + (o.has("rfc2217") ? 1 : 0);
  if (transports > 1) throw cli::UsageError("hilbench serve: --link, --attach, --tcp and --rfc2217 are alternatives; give one");
  DeviceOptions& d = s.device;
  const std::string baud = o.has("baud") ? o.get("baud") : "";
  if (baud == "auto") {
    d.baud_auto = true;
  } else if (!baud.empty()) {
    const long long b = o.get_integer("baud");
    if (b < 300 || b > 4'000'000) throw cli::UsageError("hilbench serve: --baud: expected 300..4000000 or auto, got " + baud);
    d.baud = static_cast<long>(b);
  }
  d.boot_ms = o.get_double("boot-ms");
  if (d.boot_ms < 0) throw cli::UsageError("hilbench serve: --boot-ms must be >= 0");
  if (o.has("no-reset-on-open")) d.reset_on_open = false;
  const std::string clock = o.get("clock");
  if (clock == "real") {
    s.clock = ClockMode::real;
  } else if (clock == "lockstep") {
    s.clock = ClockMode::lockstep;
  } else {
    throw cli::UsageError("hilbench serve: --clock: expected real or lockstep, got '" + clock + "'");
  }
  s.ts_s = o.get_double("ts");
  if (!(s.ts_s > 0)) throw cli::UsageError("hilbench serve: --ts must be > 0 seconds");
  const long long seed = o.get_integer("seed");
  if (seed < 0) throw cli::UsageError("hilbench serve: --seed must be >= 0");
  d.seed = static_cast<std::uint64_t>(seed);
  const long long micros = o.get_integer("micros-start");
  if (micros < 0 || micros > 0xFFFFFFFFLL) throw cli::UsageError("hilbench serve: --micros-start: expected 0..4294967295");
  d.micros_start_us = static_cast<std::uint32_t>(micros);
  if (auto v = o.find("record")) s.record = *v;
  if (auto v = o.find("vcd")) s.vcd = *v;
  if (auto v = o.find("vcd-signals")) s.vcd_signals = *v;
  // Values the device file owns: set only when given, so that the file's stay in effect otherwise.
  if (o.has("i2c-us")) {
    d.i2c_read_us = o.get_double("i2c-us");
    if (!(*d.i2c_read_us >= 0)) throw cli::UsageError("hilbench serve: --i2c-us: expected a number of microseconds >= 0");
  }
  if (o.has("i2c-jitter")) d.i2c_jitter = o.get("i2c-jitter");
  if (o.has("loop-jitter")) d.loop_jitter = o.get("loop-jitter");
  if (o.has("pwm")) d.pwm = o.get("pwm");
  if (auto v = o.find("integrator")) d.integrator = {{"method", *v}};  // validated when the plant loads
  s.realtime = !o.has("no-realtime");
  s.pacing = parse_pacing(o.get("pacing"), "--pacing");
  if (auto v = o.find("control")) s.control = *v;
  if (auto v = o.find("control-token")) s.control_token = *v;
  if (auto v = o.find("http")) s.http = *v;
  s.http_rate_hz = o.get_double("http-rate");
  if (!(s.http_rate_hz >= 1 && s.http_rate_hz <= 1000)) throw cli::UsageError("hilbench serve: --http-rate: expected 1..1000 frames per second");
  d.faults = o.all("fault");
  return s;
}

int run_serve(const cli::ParsedOptions& options) {
  const ServeOptions serve = parse_serve_options(options);
  boost::asio::io_context io;
  ServeSession session(io, serve);
  // Lockstep time is paced by the host's commands; a device that takes none would never run its loop.
  if (serve.clock == ClockMode::lockstep && session.protocol().command.fields().empty()) {
    throw cli::UsageError("hilbench serve: --clock lockstep: protocol '" + session.protocol().name +
                          "' takes no commands, so no host bytes can pace its loop; serve it in real time, or listen to it in "
                          "lockstep from a scenario (hilbench run, \"controller\": {\"type\": \"listen\"})");
  }
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
  std::cout << session.start() << std::endl;  // flushed: scripts wait for this line
  // The effective device settings and where each came from (flag, device or protocol file, built-in) on
  // the line after, so that scripts reading the ready line see it unchanged.
  std::cout << "settings " << session.device().settings_text() << std::endl;
  io.run();
  session.stop();  // after run() has returned: it finishes pending record rows on this io_context
  // One machine-readable line of final counters; the record (if any) is complete at this point.
  std::cout << "stopped " << session.stats_json().dump() << std::endl;
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "serve",
    .summary = "be the device: serve the MCU protocol on a pty, tty or TCP port",
    .alternatives = {{"link", "attach", "tcp", "rfc2217"}},
    .description =
        "Prints 'ready <link> -> <slave> (<plant>, <baud> baud)' when serving, then serves until SIGINT or SIGTERM.\n"
        "Like a USB Arduino, the MCU resets when a host opens the port: boot takes --boot-ms, then the banner\n"
        "line and one packet. Each 4-byte command is answered by one telemetry packet, with the real device's\n"
        "timing (wire time at the baud rate, loop polling, the 546 us I2C read). In lockstep no time is waited:\n"
        "command k is taken to arrive k*ts after the boot packet and the reply is written at once.\n"
        "SPEC: fixed[:US] | uniform:LO:HI | normal:MEAN:SD[:LO:HI], microseconds, drawn from --seed.\n"
        "--http serves a live web dashboard (open http://HOST:PORT/ in a browser): the device drawn and\n"
        "plotted, with the potentiometer, taps, faults and reset; the ready line names its address.",
    .options = {{"plant", "NAME", "preset name or plant JSON", "aeroshield"},
                {"link", "PATH", "symlink to the new pty's slave (default ./<plant>.tty)", ""},
                {"attach", "TTY", "use an existing serial device instead of a new pty", ""},
                {"tcp", "HOST:PORT", "serve the byte stream to one TCP client at a time", ""},
                {"rfc2217", "HOST:PORT", "serve one RFC 2217 (Telnet COM port) client at a time: pyserial rfc2217:// URLs", ""},
                {"baud", "N|auto", "device baud rate (default: the protocol file's, 250000 for the AeroShield); auto follows the host's setting on the pty", ""},
                {"boot-ms", "MS", "time from reset to the banner", "2000"},
                {"no-reset-on-open", "", "boot once at start instead of at every host open", ""},
                {"clock", "MODE", "real or lockstep", "real"},
                {"ts", "S", "host sample period in lockstep", "0.02"},
                {"pacing", "MODE", "real clock: precise (a release thread spinning before each byte) or batched (one shared thread, no spin, wake-ups >= 250 us apart)", "precise"},
                {"seed", "N", "seed of every random draw (jitter, faults)", "1"},
                {"micros-start", "US", "micros() at the start of setup() (test the 32-bit wrap)", "0"},
                {"record", "FILE.csv", "one row per packet sent", ""},
                {"vcd", "FILE.vcd", "trace the UART lines, the modelled I2C read window and the plant (GTKWave)", ""},
                {"vcd-signals", "LIST", "groups in --vcd: uart,i2c,plant (default all)", ""},
                {"i2c-us", "US", "AS5600 read duration (default: the device file's timing.i2c_read_us, 546.3 for the AeroShield)", ""},
                {"i2c-jitter", "SPEC", "distribution of the I2C read duration (default: fixed)", ""},
                {"loop-jitter", "SPEC", "delay from a command's last byte to the loop noticing it (default: uniform over the device file's uart.loop_period_us)", ""},
                {"pwm", "MODE", "percent -> PWM: saturate (seed text) or avr (published sketch wrap-around) (default: the device file's actuator.pwm)", ""},
                {"control", "HOST:PORT", "JSON control channel (127.0.0.1:0 picks a free port; the ready line names it)", ""},
                {"control-token", "TOKEN", "required in every control request; needed to bind beyond loopback", ""},
                {"http", "HOST:PORT", "live web dashboard (127.0.0.1:0 picks a free port; beyond loopback needs --control-token)", ""},
                {"http-rate", "HZ", "dashboard state frames per second", "60"},
                {"fault", "NAME:K=V,...", "inject a fault from the start; one this device lacks is refused (docs/control-and-faults.md)", "", true},
                {"integrator", "cvode|rk4", "the plant's integrator (default: the plant file's)", ""},
                {"no-realtime", "", "do not ask for SCHED_FIFO or lock memory", ""}},
    .run = run_serve,
});

}  // namespace
}  // namespace hilbench
