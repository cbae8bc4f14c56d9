// hilbench lab: a class's worth of emulated devices in one process (lab/lab_session.hpp).
#include <iostream>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include "cli/command.hpp"
#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "lab/lab_session.hpp"

namespace hilbench {
namespace {

LabSpec lab_spec(const cli::ParsedOptions& o) {
  const bool file = o.positional().size() == 1;
  if (file == o.has("seats")) throw cli::UsageError("hilbench lab: give a lab file (LAB.json) or --seats N, not both");
  for (const char* only_short : {"plant", "link-dir", "tcp", "record-dir", "seed", "boot-ms"}) {
    if (file && o.has(only_short)) {
      throw cli::UsageError(std::string("hilbench lab: --") + only_short + " belongs to the short form (--seats N); in a lab file it is a seat's key");
    }
  }
  nlohmann::json lab;
  std::string source = "hilbench lab";
  if (file) {
    source = o.positional().front();
    lab = read_json_file(source);
  } else {
    ShortLab s;
    s.seats = static_cast<int>(o.get_integer("seats"));
    s.plant = o.get("plant");
    s.link_dir = o.get("link-dir");
    if (o.has("tcp")) s.tcp_base = o.get("tcp");
    if (o.has("record-dir")) s.record_dir = o.get("record-dir");
    const long long seed = o.get_integer("seed");
    if (seed < 0) throw cli::UsageError("hilbench lab: --seed must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
    s.boot_ms = o.get_double("boot-ms");
    lab = short_lab_json(s);
  }
  // The lab-wide flags override the file's keys.
  if (o.has("control")) lab["control"] = o.get("control");
  if (o.has("control-token")) lab["token"] = o.get("control-token");
  if (o.has("http")) lab["http"] = o.get("http");
  if (o.has("pacing")) lab["pacing"] = o.get("pacing");
  if (o.has("no-realtime")) lab["realtime"] = false;
  return parse_lab(lab, source);
}

int run_lab(const cli::ParsedOptions& options) {
  LabSpec spec = lab_spec(options);
  boost::asio::io_context io;
  LabSession lab(io, std::move(spec));
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
  for (const std::string& line : lab.start()) std::cout << line << "\n";
  std::cout.flush();  // scripts wait for the ready line
  io.run();
  lab.stop();  // every seat: its pending record rows written
  std::cout << "stopped " << lab.stats_json().dump() << std::endl;
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "lab",
    .summary = "a whole lab: many emulated devices (seats) in one server, addressed by name",
    .positional = "[LAB.json]",
    .description =
        "Serves every seat of a lab file (docs/lab.md), or --seats N seats s01..sNN of one plant on\n"
        "DIR/sNN.tty links (or TCP ports from --tcp HOST:BASEPORT), each exactly as `hilbench serve` would:\n"
        "same protocol, reset on open, faults, clock, record. Prints 'seat NAME WHERE (PLANT, BAUD baud)' per\n"
        "seat, then 'ready lab N seats [control HOST:PORT] [http HOST:PORT]'; serves until SIGINT or SIGTERM,\n"
        "then prints 'stopped {json}' with every seat's counters. Control requests name their seat:\n"
        "{\"seat\": \"s07\", \"cmd\": \"tap\", ...}; --control-token (the teacher's) opens every seat, a\n"
        "seat's own \"token\" only that seat. --http serves a grid of every seat, each linking to its page.",
    .options = {{"seats", "N", "short form: N seats of --plant", ""},
                {"plant", "NAME", "short form: every seat's plant (preset or file)", "aeroshield"},
                {"link-dir", "DIR", "short form: the seats' pty links DIR/s01.tty ...", "lab"},
                {"tcp", "HOST:BASEPORT", "short form: seats on TCP ports BASEPORT, BASEPORT+1, ... (0: each a free port)", ""},
                {"record-dir", "DIR", "short form: a packet record per seat, DIR/s01.csv ...", ""},
                {"seed", "N", "short form: seat k's seed is N+k-1", "1"},
                {"boot-ms", "MS", "short form: time from reset to the banner", "2000"},
                {"control", "HOST:PORT", "the lab's control channel (127.0.0.1:0 picks a free port)", ""},
                {"control-token", "TOKEN", "the teacher's token: opens every seat; needed beyond loopback unless every seat has one", ""},
                {"http", "HOST:PORT", "the lab's dashboard grid (127.0.0.1:0 picks a free port)", ""},
                {"pacing", "MODE", "batched (one release thread, no spin: the lab's default) or precise (a spinning thread per seat)", ""},
                {"no-realtime", "", "do not ask for SCHED_FIFO or lock memory", ""}},
    .max_positional = 1,
    .run = run_lab,
});

}  // namespace
}  // namespace hilbench
