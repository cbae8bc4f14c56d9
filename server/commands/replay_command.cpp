// hilbench replay: play a recorded run (a `serve --record` CSV or a scenario's trace.csv) into the
// live web dashboard, for a class that watches a run again without the bench running.
#include <iostream>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include "cli/command.hpp"
#include "control/control_dispatch.hpp"
#include "http/dashboard_server.hpp"
#include "http/replay_source.hpp"

namespace hilbench {
namespace {

int run_replay(const cli::ParsedOptions& options) {
  if (options.positional().size() != 1) throw cli::UsageError("hilbench replay: expected one TRACE.csv (a --record CSV or a scenario's trace.csv)");
  const std::string file = options.positional().front();
  const double speed = options.get_double("speed");
  if (!(speed > 0 && speed <= 1000)) throw cli::UsageError("hilbench replay: --speed: expected a factor in (0, 1000]");
  const double rate = options.get_double("http-rate");
  if (!(rate >= 1 && rate <= 1000)) throw cli::UsageError("hilbench replay: --http-rate: expected 1..1000 frames per second");
  const std::string token = options.has("control-token") ? options.get("control-token") : "";

  ReplaySource replay(file, speed, options.has("loop"));
  if (options.has("paused")) (void)replay.control({{"cmd", "pause"}});
  boost::asio::io_context io;
  // Same envelope (JSON object, token, errors) as a live session's control requests.
  ControlDispatcher dispatcher(token, [&](const nlohmann::json& request) { return replay.control(request); });
  DashboardServer http(io, DashboardOptions{options.get("http"), token, "", rate},
                       DashboardHooks{[&] { return replay.info(); }, [&] { return replay.sample(); },
                                      [&](nlohmann::json request) { return dispatcher.respond(std::move(request)); }});
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
  std::cout << "ready replay " << file << " (" << (replay.format() == ReplaySource::Format::record ? "record" : "trace") << ", "
            << replay.rows() << " rows, " << replay.duration_s() << " s) http " << http.endpoint() << std::endl;
  io.run();
  http.stop();
  std::cout << "stopped " << http.stats().dump() << std::endl;
  return 0;
}

HILBENCH_REGISTRATION = cli::CommandRegistry::instance().add({
    .name = "replay",
    .summary = "replay a recorded run (--record CSV or a scenario trace.csv) in the web dashboard",
    .positional = "TRACE.csv",
    .description =
        "Serves the same page as `serve --http`, fed from the file instead of a running device: open\n"
        "http://HOST:PORT/ in a browser. The page's controls become play/pause, a time slider and the speed;\n"
        "the device cannot be tapped or faulted. Prints 'ready replay FILE (...) http HOST:PORT', serves\n"
        "until SIGINT or SIGTERM.",
    .options = {{"http", "HOST:PORT", "dashboard address (port 0 picks a free one; beyond loopback needs --control-token)", "127.0.0.1:8080"},
                {"speed", "X", "playback speed factor", "1"},
                {"loop", "", "start over at the end", ""},
                {"paused", "", "start paused at the beginning", ""},
                {"http-rate", "HZ", "state frames per second", "60"},
                {"control-token", "TOKEN", "required by the page (asked for) and every request", ""}},
    .max_positional = 1,
    .run = run_replay,
});

}  // namespace
}  // namespace hilbench
