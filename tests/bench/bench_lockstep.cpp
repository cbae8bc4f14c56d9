// Lockstep speed: simulated seconds per wall second of the scenario loop (boot packet to last sample),
// best of N runs, for
//   (a) the AeroShield PID scenario with the in-process controller (fixtures/scenarios/aeroshield-pid-steps.json,
//       which integrates with RK4 at 2 ms; (a') is the same on the preset's CVODE),
//   (b) the Furuta LQR scenario (fixtures/scenarios/furuta-lqr-balance.json),
//   (c) the external Python client (clients/python/examples/pid.py) over a real pty at 100 Hz,
// plus the bare session: one command through the MemoryTransport, no controller, no trace.
// Usage: bench_lockstep [REPEATS]   (prints a table; not a test: numbers depend on the machine)
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "scenario/scenario_runner.hpp"
#include "support/run_process.hpp"
#include "support/temp_dir.hpp"
#include "transport/memory_transport.hpp"

using namespace hilbench;

namespace {

struct Best {
  double simulated_s = 0, wall_s = 1e300;
  nlohmann::json integrator;
};

Best run_scenario(const std::filesystem::path& file, int repeats) {
  Best best;
  for (int i = 0; i < repeats; ++i) {
    scenario::ScenarioRunner runner(scenario::load_scenario(file), scenario::RunOptions{});
    const scenario::RunResult r = runner.run();
    if (!r.pass) std::fprintf(stderr, "warning: %s did not pass\n", file.c_str());
    if (r.loop_wall_s < best.wall_s) best = {r.simulated_s, r.loop_wall_s, r.counters["integrator"]};
  }
  return best;
}

double bare_session_us_per_command(int commands) {
  boost::asio::io_context io;
  ServeOptions o;
  o.clock = ClockMode::lockstep;
  o.ts_s = 0.02;
  o.realtime = false;
  auto transport = std::make_unique<MemoryTransport>();
  MemoryTransport* line = transport.get();
  ServeSession session(io, o, std::move(transport));
  (void)session.start();
  line->host_open(0);
  (void)line->host_take();
  std::uint8_t b[4];
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < commands; ++i) {
    const float u = 30.0f + static_cast<float>(i % 7);  // a changing command: a new PWM, an input change
    std::memcpy(b, &u, 4);
    line->host_write(b, 0);
    (void)line->host_take();
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / commands * 1e6;
}

void row(const char* what, const Best& b, double target) {
  const double factor = b.simulated_s / b.wall_s;
  std::printf("| %-52s | %7.1f s | %8.4f s | %8.0fx | %s |\n", what, b.simulated_s, b.wall_s, factor,
              target > 0 ? (factor >= target ? "met" : "NOT met") : "-");
  if (!b.integrator.is_null()) std::printf("|   integrator: %s\n", b.integrator.dump().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::filesystem::path scenarios = std::filesystem::path(test::source_dir()) / "fixtures" / "scenarios";
  std::printf("bare session (MemoryTransport, 20 ms host period): %.2f us per command\n\n", bare_session_us_per_command(20000));
  std::printf("| scenario | simulated | loop wall (best of %d) | x real time | target |\n|---|---|---|---|---|\n", repeats);
  row("(a) aeroshield-pid-steps, in-process PID, 50 Hz", run_scenario(scenarios / "aeroshield-pid-steps.json", repeats), 5000);
  test::TempDir cvode_dir;
  {
    // The same scenario on the preset's own CVODE settings: what a scenario costs without the override.
    nlohmann::json s;
    std::ifstream(scenarios / "aeroshield-pid-steps.json") >> s;
    s.erase("overrides");
    row("(a') the same on the preset's CVODE (no override)", run_scenario(cvode_dir.write("pid-cvode.json", s.dump()), repeats), 0);
  }
  row("(b) furuta-lqr-balance, in-process LQR, 200 Hz", run_scenario(scenarios / "furuta-lqr-balance.json", repeats), 0);
  // (c): the shipped external-host scenario at 100 Hz.
  test::TempDir dir;
  nlohmann::json s;
  std::ifstream(scenarios / "aeroshield-python-pid.json") >> s;
  s["controller"]["period_s"] = 0.01;
  s["assert"] = nlohmann::json::array({{{"signal", "theta_deg"}, {"metric", "final"}, {"near", 60}, {"tol", 3}}});
  s.erase("events");
  const auto file = dir.write("python-100hz.json", s.dump());
  row("(c) python pid.py over a pty, lockstep, 100 Hz", run_scenario(file, std::min(repeats, 3)), 200);
  return 0;
}
