// `hilbench run` and `hilbench suite` on real scenario files: the shipped suite, the failing example,
// lockstep determinism, and the specific message for each kind of bad file (rejected before running).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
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
  // --shard 1/1: the whole suite even on a CI runner whose shard variables are set.
  const auto r = run_hilbench({"suite", scenarios().string(), "-j", "2", "--junit", junit.string(), "--out", (dir / "runs").string(),
                               "--no-plot", "--shard", "1/1"});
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
        BadFile{"tags that are not a list", "/tags", "\"slow\"", "tags: expected an array of tag names"},
        BadFile{"a tag with a space", "/tags", R"(["real clock"])", "tags[0]: expected a tag name without spaces or commas"},
        BadFile{"unknown integrator", "/overrides", R"({"integrator": {"method": "euler"}})",
                "overrides.integrator.method: expected \"cvode\", \"arkode\" or \"rk4\", got \"euler\""}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.what;
      for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

// The PASS lines' scenario names of a suite run's stdout.
std::set<std::string> passed(const std::string& out) {
  std::set<std::string> names;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("PASS ", 0) == 0) names.insert(line.substr(5, line.find(' ', 5) - 5));
  }
  return names;
}

TEST(ScenarioSuite, ShardsRunDisjointSharesThatTogetherAreTheSuiteAndRecordTheirDurations) {
  TempDir dir;
  const fs::path suite = dir / "suite";
  fs::create_directories(suite);
  const std::vector<std::string> stems{"aeroshield-pid-steps", "aeroshield-torque-pulse", "furuta-lqr-balance",
                                       "balboa-held-wheel-steps"};
  for (const auto& stem : stems) fs::copy_file(scenarios() / (stem + ".json"), suite / (stem + ".json"));
  const std::string durations = (dir / "durations.json").string();
  std::set<std::string> all;
  std::size_t total = 0;
  std::vector<std::string> reports;
  for (const char* shard : {"1/2", "2/2"}) {
    reports.push_back((dir / ("junit-" + std::to_string(reports.size() + 1) + ".xml")).string());
    const auto r = run_hilbench({"suite", suite.string(), "--shard", shard, "--no-plot", "--out", (dir / "runs").string(),
                                 "--durations-out", durations, "--junit", reports.back()});
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find(std::string("shard ") + shard + " (from --shard): "), std::string::npos) << r.out;
    const auto mine = passed(r.out);
    total += mine.size();
    all.insert(mine.begin(), mine.end());
  }
  EXPECT_EQ(total, stems.size());  // disjoint ...
  EXPECT_EQ(all.size(), stems.size());  // ... and together the suite (names from each result.json)
  const auto times = nlohmann::json::parse(read(durations));
  EXPECT_EQ(times.size(), stems.size()) << times.dump();  // each shard's times merged into one file
  // The shards' reports as one, read back by a real XML parser.
  const std::string merged = (dir / "junit.xml").string();
  const auto m = run_hilbench({"junit-merge", merged, reports[0], reports[1], "--expect-tests", "4"});
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  EXPECT_NE(m.out.find("junit-merge: 2 files, 2 suites, 4 tests, 0 failures, 0 errors"), std::string::npos) << m.out;
  const auto check = run_process({"/usr/bin/python3", "-c",
                                  "import sys, xml.etree.ElementTree as E\n"
                                  "r = E.parse(sys.argv[1]).getroot()\n"
                                  "assert r.tag == 'testsuites' and r.get('tests') == '4', r.attrib\n"
                                  "print(sorted(c.get('name') for c in r.iter('testcase')))\n",
                                  merged});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  for (const auto& stem : stems) EXPECT_NE(check.out.find("'" + stem + "'"), std::string::npos) << check.out;
  const auto short_count = run_hilbench({"junit-merge", merged, reports[0], "--expect-tests", "4"});
  EXPECT_EQ(short_count.exit_code, 2);
  EXPECT_NE(short_count.err.find("tests in the reports, expected 4 (a shard missing or run twice?)"), std::string::npos) << short_count.err;
  const auto missing_report = run_hilbench({"junit-merge", (dir / "x.xml").string(), reports[0], (dir / "nosuch.xml").string()});
  EXPECT_EQ(missing_report.exit_code, 2);
  EXPECT_NE(missing_report.err.find("nosuch.xml: cannot read it"), std::string::npos) << missing_report.err;
  EXPECT_FALSE(fs::exists(dir / "x.xml"));
  std::ofstream(dir / "broken.xml") << "<testsuites>\n<testsuite>\n";
  const auto broken = run_hilbench({"junit-merge", (dir / "x.xml").string(), (dir / "broken.xml").string()});
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.err.find("broken.xml:"), std::string::npos) << broken.err;
  EXPECT_NE(broken.err.find("invalid XML"), std::string::npos) << broken.err;
  // Balanced by those times, from a Kubernetes Indexed Job's variable; both shares still the suite.
  std::size_t balanced = 0;
  for (const char* index : {"0", "1"}) {
    const auto r = run_process({"/usr/bin/env", std::string("JOB_COMPLETION_INDEX=") + index, hilbench_binary(), "suite",
                                suite.string(), "--shard-total", "2", "--durations", durations, "--no-plot", "--out",
                                (dir / "runs2").string()});
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("(from JOB_COMPLETION_INDEX and --shard-total): "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("balanced by past durations"), std::string::npos) << r.out;
    balanced += passed(r.out).size();
  }
  EXPECT_EQ(balanced, stems.size());
  // Bazel's shard variables, and its status file touched.
  const fs::path status = dir / "shard-status";
  const auto bazel = run_process({"/usr/bin/env", "TEST_SHARD_INDEX=0", "TEST_TOTAL_SHARDS=4",
                                  "TEST_SHARD_STATUS_FILE=" + status.string(), hilbench_binary(), "suite", suite.string(),
                                  "--no-plot", "--out", (dir / "runs3").string()});
  EXPECT_EQ(bazel.exit_code, 0) << bazel.out << bazel.err;
  EXPECT_TRUE(fs::exists(status));
  // A count that is missing is an error naming what to give.
  const auto missing = run_process({"/usr/bin/env", "JOB_COMPLETION_INDEX=0", hilbench_binary(), "suite", suite.string()});
  EXPECT_EQ(missing.exit_code, 2) << missing.out << missing.err;
  EXPECT_NE(missing.err.find("give --shard-total N or HILBENCH_SHARDS"), std::string::npos) << missing.err;
}

TEST(ScenarioSuite, TagsSelectScenariosAndRepeatRunsEachNTimesReportingEveryRun) {
  TempDir dir;
  const fs::path suite = dir / "suite";
  fs::create_directories(suite);
  const std::vector<std::pair<std::string, std::vector<std::string>>> tagged{
      {"aeroshield-pid-steps", {"aeroshield", "fast"}}, {"furuta-lqr-balance", {"furuta", "fast"}},
      {"aeroshield-torque-pulse", {"aeroshield"}}};
  for (const auto& [stem, tags] : tagged) {
    nlohmann::json j = nlohmann::json::parse(read(scenarios() / (stem + ".json")));
    j["tags"] = tags;
    std::ofstream(suite / (stem + ".json")) << j.dump(2);
  }
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"suite", suite.string(), "--no-plot", "--out", (dir / "runs").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_hilbench(args);
  };
  auto r = run({"--tag", "fast"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(passed(r.out), (std::set<std::string>{"aeroshield-pid-steps", "furuta-lqr-balance"})) << r.out;
  EXPECT_NE(r.out.find("tags: 2 of 3 scenarios selected"), std::string::npos) << r.out;
  r = run({"--tag", "aeroshield", "--exclude-tag", "fast"});
  EXPECT_EQ(passed(r.out), (std::set<std::string>{"aeroshield-torque-pulse"})) << r.out;
  r = run({"--tag", "furuta", "--tag", "nosuch"});  // any of the tags
  EXPECT_EQ(passed(r.out), (std::set<std::string>{"furuta-lqr-balance"})) << r.out;

  const auto junit = dir / "repeat.xml";
  r = run({"--tag", "furuta", "--repeat", "3", "--junit", junit.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* k : {"#1", "#2", "#3"}) EXPECT_NE(r.out.find(std::string("PASS furuta-lqr-balance ") + k), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("repeat: 3 runs of each of 1 scenarios; 0 flaky"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("suite: 3 runs, 3 passed"), std::string::npos) << r.out;
  for (const char* k : {"1", "2", "3"}) EXPECT_TRUE(fs::exists(dir / "runs" / "furuta-lqr-balance" / (std::string("repeat-") + k) / "result.json"));
  const std::string xml = read(junit);
  std::size_t cases = 0;
  for (auto at = xml.find("<testcase "); at != std::string::npos; at = xml.find("<testcase ", at + 1)) ++cases;
  EXPECT_EQ(cases, 3u) << xml;
}

}  // namespace
}  // namespace hilbench::test
