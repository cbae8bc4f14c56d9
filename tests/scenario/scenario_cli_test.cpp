// `hilbench run` and `hilbench suite` on real scenario files: the shipped suite, the failing example,
// lockstep determinism, and the specific message for each kind of bad file (rejected before running).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

namespace fs = std::filesystem;

fs::path scenarios() { return fs::path(source_dir()) / "fixtures" / "scenarios"; }

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ScenarioSuite, ShippedSuitePassesWithTwoJobsAndTheJUnitFileHasOneTestcaseEach) {
  TempDir dir;
  const auto junit = dir / "junit.xml";
  const auto r = run_hilbench({"suite", scenarios().string(), "-j", "2", "--junit", junit.string(), "--out", (dir / "runs").string(), "--no-plot"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(scenarios())) files += e.path().extension() == ".json";
  EXPECT_GE(files, 12u);
  // Validated by a real XML parser (Python's xml.etree), not by string matching.
  const auto check = run_process({"/usr/bin/python3", "-c",
                                  "import sys, xml.etree.ElementTree as E\n"
                                  "r = E.parse(sys.argv[1]).getroot()\n"
                                  "cases = r.findall('.//testcase')\n"
                                  "bad = [c.get('name') for c in cases if c.find('failure') is not None or c.find('error') is not None]\n"
                                  "print(len(cases), len(set(c.get('name') for c in cases)), len(bad))\n",
                                  junit.string()});
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_EQ(check.out, std::to_string(files) + " " + std::to_string(files) + " 0\n");
  EXPECT_NE(r.out.find("suite: " + std::to_string(files) + " scenarios, " + std::to_string(files) + " passed"), std::string::npos) << r.out;
}

TEST(ScenarioRun, FailingExampleExitsOneAndNamesItsAssertionAndMeasuredValue) {
  TempDir dir;
  const auto r = run_hilbench({"run", (scenarios() / "failing" / "aeroshield-impossible-settling.json").string(), "--out",
                               dir.path().string(), "--junit", (dir / "j.xml").string()});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  // The line names the assertion and its measured value: "... measured 1.48 s, expected below 0.2".
  const std::string head = "FAIL assert[1] theta_deg settling_time [0, 6] s ref 30 band 2: measured ";
  const std::string tail = " s, expected below 0.2";
  const std::size_t at = r.out.find(head);
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::size_t end = r.out.find(tail, at + head.size());
  ASSERT_NE(end, std::string::npos) << r.out;
  const double measured = std::stod(r.out.substr(at + head.size(), end - at - head.size()));
  EXPECT_GT(measured, 0.2);
  EXPECT_NE(r.out.find("PASS assert[0]"), std::string::npos);
  const auto result = nlohmann::json::parse(read(dir / "result.json"));
  EXPECT_EQ(result["status"], "fail");
  EXPECT_FALSE(result["assertions"][1]["pass"].get<bool>());
  EXPECT_NEAR(result["assertions"][1]["measured"].get<double>(), measured, 0.01);
  EXPECT_NE(read(dir / "j.xml").find("<failure message=\"FAIL assert[1] theta_deg settling_time"), std::string::npos);
}

TEST(ScenarioRun, SameSeedGivesAByteIdenticalTraceInLockstep) {
  TempDir dir;
  const auto file = (scenarios() / "aeroshield-seed-jitter.json").string();
  const auto run = [&](const std::string& name, const std::string& seed) {
    const auto r = run_hilbench({"run", file, "--out", (dir / name).string(), "--seed", seed, "--no-plot"});
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    return read(dir / name / "trace.csv");
  };
  const std::string a = run("a", "5"), b = run("b", "5"), c = run("c", "6");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c) << "the jitter is drawn from the seed";
}

TEST(ScenarioRun, AListeningHostsTraceIsByteIdenticalForTheSameSeed) {
  // The device runs its own loop and the host only listens (the Balboa sketch's text lines): the host's
  // sample instants are the clock, so the run is as repeatable as one the host drives.
  TempDir dir;
  const auto file = (scenarios() / "balboa-firmware-sketch-falls.json").string();
  const auto run = [&](const std::string& name, const std::string& seed) {
    const auto r = run_hilbench({"run", file, "--out", (dir / name).string(), "--seed", seed, "--no-plot"});
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    return read(dir / name / "trace.csv");
  };
  const std::string a = run("a", "3"), b = run("b", "3"), c = run("c", "4");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c) << "the IMU noise is drawn from the seed";
}

struct BadFile {
  const char* what;
  std::string edit_key, edit_value;  // JSON pointer into the base scenario, and the new JSON there
  std::string message;
};

nlohmann::json base_scenario() {
  return nlohmann::json::parse(R"({
    "name": "bad", "plant": "aeroshield", "duration_s": 10,
    "controller": {"type": "pid", "period_s": 0.02, "ref": 30},
    "events": [{"at_s": 5, "tap": {"dtheta": 1.0}}],
    "assert": [{"signal": "theta_deg", "metric": "final", "near": 30, "tol": 2}]
  })");
}

TEST(ScenarioRun, AnIntegratorOverrideRunsThePlantOnRk4) {
  TempDir dir;
  nlohmann::json j = base_scenario();
  j["overrides"] = {{"integrator", {{"method", "rk4"}, {"rk4_step_s", 0.001}}}};
  const auto file = dir.write("rk4.json", j.dump(2));
  const auto r = run_hilbench({"run", file.string(), "--out", (dir / "out").string(), "--no-plot"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto result = nlohmann::json::parse(std::ifstream(dir / "out" / "result.json"));
  // RK4 evaluates the right-hand side exactly four times a step (CVODE about 1.5), and takes at least
  // one step per millisecond.
  const auto& integration = result["counters"]["integrator"];
  EXPECT_EQ(integration["rhs_evaluations"].get<long>(), 4 * integration["steps"].get<long>()) << integration.dump();
  EXPECT_GE(integration["steps"].get<long>(), 10000) << integration.dump();
}

class BadScenario : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadScenario, IsRejectedBeforeRunningWithItsSpecificMessage) {
  const BadFile& p = GetParam();
  TempDir dir;
  nlohmann::json j = base_scenario();
  j[nlohmann::json::json_pointer(p.edit_key)] = nlohmann::json::parse(p.edit_value);
  const auto file = dir.write("bad.json", j.dump(2));
  const auto r = run_hilbench({"run", file.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2) << p.what << "\n" << r.out << r.err;
  EXPECT_NE(r.err.find(file.string() + ": " + p.message), std::string::npos) << p.what << "\nstderr: " << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "trace.csv")) << "nothing may run";
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, BadScenario,
    ::testing::Values(
        BadFile{"unknown key", "/colour", "\"red\"", "colour: unknown key (allowed: assert, boot_ms, boot_state, clock, controller"},
        BadFile{"unknown key in an assertion", "/assert/0/tolerance", "2", "assert[0].tolerance: unknown key"},
        BadFile{"unknown signal", "/assert/0/signal", "\"thetta_deg\"", "assert[0].signal: unknown signal 'thetta_deg' (known: "},
        BadFile{"unknown metric", "/assert/0/metric", "\"median\"", "assert[0].metric: unknown metric 'median' (known: final, min, max"},
        BadFile{"unknown plant", "/plant", "\"nosuch\"", "plant: unknown plant 'nosuch' (presets: aeroshield"},
        BadFile{"event after the run", "/events/0/at_s", "30", "events[0].at_s: 30 s is outside the run [0, 10] s"},
        BadFile{"window outside the run", "/assert/0/to_s", "12", "assert[0].to_s: 12 s is outside the run [0, 10] s"},
        BadFile{"negative time", "/assert/0/from_s", "-1", "assert[0].from_s: -1 s is outside the run [0, 10] s"},
        BadFile{"unknown event", "/events/0", R"({"at_s": 1, "poke": {}})", "events[0].poke: unknown event (known: tap, fault"},
        BadFile{"bad event request", "/events/0", R"({"at_s": 1, "fault": {"name": "gremlins"}})", "events[0].fault: unknown fault 'gremlins'"},
        BadFile{"unknown controller", "/controller/type", "\"fuzzy\"", "controller.type: unknown controller 'fuzzy' (known: command, listen, balboa_rocky, lqr"},
        BadFile{"unknown controller key", "/controller/kp", "1", "controller.kp: unknown key"},
        BadFile{"counter with a curve metric", "/assert/0", R"({"signal": "commands", "metric": "max", "below": 1})",
                "assert[0].metric: 'commands' is a counter: use count"},
        BadFile{"initial state that is not a state", "/initial", R"({"command": 1})", "initial.command: not a plant state"},
        BadFile{"one-field controller on a two-field protocol", "/plant", "\"balboa-seed002\"",
                "controller.type: 'pid' drives 1 command field; protocol 'balboa' takes 2 (left, right)"},
        BadFile{"two-field controller on a one-field protocol", "/controller", R"({"type": "balboa_rocky", "period_s": 0.01})",
                "controller.type: 'balboa_rocky' drives 2 command fields; protocol 'aeroshield' takes 1 (control)"},
        BadFile{"open-loop schedule for a field the protocol lacks", "/controller",
                R"({"type": "open_loop", "period_s": 0.02, "command": {"thrust": 50}})",
                "controller.command.thrust: aeroshield.command: no field \"thrust\" (fields: control)"},
        BadFile{"plant whose protocol takes no commands", "/plant", "\"balboa-seed002-firmware\"",
                "plant: protocol 'balboa-text' takes no commands"},
        BadFile{"listening to a device that takes commands", "/controller", R"({"type": "listen", "period_s": 0.02})",
                "controller.type: listen is for a device that takes no commands and prints text lines; protocol 'aeroshield' takes commands"},
        BadFile{"unknown integrator", "/overrides", R"({"integrator": {"method": "euler"}})",
                "overrides.integrator.method: expected \"cvode\", \"arkode\" or \"rk4\", got \"euler\""}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.what;
      for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

}  // namespace
}  // namespace hilbench::test
