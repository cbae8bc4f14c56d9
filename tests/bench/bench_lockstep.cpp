// Lockstep speed: simulated seconds per wall second of the scenario loop (boot packet to last sample),
// best of N runs, for
//   (a) the AeroShield PID scenario with the in-process controller (fixtures/scenarios/aeroshield-pid-steps.json,
//       on the RK4 at 2 ms it declares); (a') the same on CVODE at the settings that were the preset's
//       default before the integrator benchmark chose RK4 (kCvodeBefore), run interleaved with (a),
//   (d) a user's 60 s, 100 Hz PID run (fixtures/scenarios/aeroshield-pid-60s-100hz.json) on the preset's
//       default, and (d') on kCvodeBefore, interleaved with (d); the ratio (d')/(d) is printed against the
//       acceptance of the default-integrator change (the default at least 2.5x faster),
//   (b) the Furuta LQR scenario (fixtures/scenarios/furuta-lqr-balance.json),
//   (c) the external Python client (clients/python/examples/pid.py) over a real pty at 100 Hz,
// plus the bare session: one command through the MemoryTransport, no controller, no trace.
// Usage: bench_lockstep [REPEATS]   (prints a table; not a test: numbers depend on the machine, ratios of
// the interleaved pairs much less)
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

// Two scenarios run alternately, repetition by repetition, so that a burst of load on the shared machine
// hits both alike; each keeps its best.
std::pair<Best, Best> run_interleaved(const std::filesystem::path& a, const std::filesystem::path& b, int repeats) {
  std::pair<Best, Best> best;
  for (int i = 0; i < repeats; ++i) {
    const Best x = run_scenario(a, 1), y = run_scenario(b, 1);
    if (x.wall_s < best.first.wall_s) best.first = x;
    if (y.wall_s < best.second.wall_s) best.second = y;
  }
  return best;
}

// The AeroShield preset's default integrator before the integrator benchmark chose RK4: CVODE, restarted at
// every new command.
const nlohmann::json kCvodeBefore = {{"method", "cvode"}, {"rtol", 1e-6}, {"atol", 1e-8}, {"max_step_s", 0.01}};

// `scenario` with its integrator replaced by kCvodeBefore, written into `dir`.
std::filesystem::path on_cvode_before(const std::filesystem::path& scenario, test::TempDir& dir) {
  nlohmann::json s;
  std::ifstream(scenario) >> s;
  s["overrides"]["integrator"] = kCvodeBefore;
  return dir.write(scenario.stem().string() + "-cvode.json", s.dump());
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
  test::TempDir cvode_dir;
  {
    const auto file = scenarios / "aeroshield-pid-steps.json";
    const auto [fast, cvode] = run_interleaved(file, on_cvode_before(file, cvode_dir), repeats);
    row("(a) aeroshield-pid-steps, in-process PID, 50 Hz", fast, 5000);
    row("(a') the same on the old default (CVODE rtol 1e-6)", cvode, 0);
  }
  {
    const auto file = scenarios / "aeroshield-pid-60s-100hz.json";
    const auto [fast, cvode] = run_interleaved(file, on_cvode_before(file, cvode_dir), repeats);
    row("(d) aeroshield-pid-60s-100hz, in-process PID, 100 Hz", fast, 0);
    row("(d') the same on the old default (CVODE rtol 1e-6)", cvode, 0);
    const double ratio = cvode.wall_s / fast.wall_s;
    std::printf("| (d) against (d'): the preset's default integrator is %.2fx faster than the old CVODE default (acceptance >= 2.5x: %s) |\n",
                ratio, ratio >= 2.5 ? "met" : "NOT met");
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
