// The command line: every wrong argument gives one line naming the problem and exit code 2.
#include <gtest/gtest.h>

#include <algorithm>

#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

void expect_usage_error(const std::vector<std::string>& args, const std::string& fragment) {
  const ProcessResult r = run_hilbench(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST(CliErrors, UnknownSubcommand) { expect_usage_error({"fly"}, "unknown command 'fly'"); }
TEST(CliErrors, UnknownOption) { expect_usage_error({"sim", "--speed", "3"}, "unknown option '--speed'"); }
TEST(CliErrors, UnknownPlant) { expect_usage_error({"sim", "--plant", "segway", "--input", "x.csv"}, "unknown plant 'segway'"); }
TEST(CliErrors, MissingFile) {
  expect_usage_error({"sim", "--input", "/nonexistent/in.csv"}, "/nonexistent/in.csv: cannot open file");
}
// A directory where a file belongs opens, and reading it used to escape as "error: basic_filebuf::underflow
// error reading the file" (exit 1, no file named; found by tests/fuzz/fuzz_control through a plant name).
TEST(CliErrors, DirectoryInsteadOfAFile) {
  TempDir dir;
  expect_usage_error({"sim", "--input", dir.path().string()}, dir.path().string() + ": is a directory, not a CSV file");
  expect_usage_error({"sim", "--plant", dir.path().string() + "/", "--input", "x.csv"}, ": is a directory, not a JSON file");
}
// A number beyond a double's range is an out_of_range error in nlohmann, not a parse error: it used to
// escape the JSON reader as "error: [json.exception.out_of_range.406] ..." (found by tests/fuzz).
TEST(CliErrors, NumberBeyondADoubleInAJsonFile) {
  TempDir dir;
  const auto plant = dir.write("big.json", R"({"model": "aeroshield", "params": {"thrust_a": 1e999}})");
  expect_usage_error({"sim", "--plant", plant.string(), "--input", "x.csv"}, "big.json: invalid JSON: number overflow parsing '1e999'");
}
// A record with a header and no rows: the fit's metric used to refuse it as "error: nrmse_fit_percent: size
// mismatch" (exit 1; found by tests/fuzz/fuzz_sim_fit_csv).
TEST(CliErrors, FitOfARecordWithoutRows) {
  TempDir dir;
  const auto record = dir.write("empty.csv", "u_vrms,y_rad\n");
  expect_usage_error({"fit", "--record", record.string()}, "empty.csv: no data rows after the header");
}
TEST(CliErrors, MissingRequiredOption) { expect_usage_error({"sim"}, "missing required option --input"); }
TEST(CliErrors, BadNumber) { expect_usage_error({"sim", "--input", "x.csv", "--dt", "fast"}, "--dt: expected a number"); }
TEST(CliErrors, OptionWithoutValue) { expect_usage_error({"sim", "--input"}, "option --input needs a value"); }
TEST(CliErrors, UnexpectedPositional) { expect_usage_error({"plants", "extra"}, "unexpected argument 'extra'"); }

TEST(CliHelp, TopLevelHelpListsEveryCommand) {
  const ProcessResult r = run_hilbench({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* c : {"sim", "plants", "fit", "bench-integrators"}) EXPECT_NE(r.out.find(c), std::string::npos) << c;
}

TEST(CliHelp, SubcommandHelpListsEveryOption) {
  const ProcessResult r = run_hilbench({"sim", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* o : {"--plant", "--input", "--dt", "--out", "--integrator", "--help"}) {
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  }
}

// The usage line is generated from the option table: every option of every command is in it (serve's
// hand-written one once lacked --fault, --integrator and --no-realtime).
TEST(CliHelp, EveryCommandsUsageLineNamesEveryOptionOfItsTable) {
  const ProcessResult top = run_hilbench({"--help"});
  std::vector<std::string> commands;
  for (std::size_t at = top.out.find("\n  "); at != std::string::npos; at = top.out.find("\n  ", at + 1)) {
    const std::size_t start = at + 3, end = top.out.find(' ', start);
    commands.push_back(top.out.substr(start, end - start));
  }
  ASSERT_GE(commands.size(), 10u) << top.out;
  for (const std::string& c : commands) {
    SCOPED_TRACE(c);
    const ProcessResult r = run_hilbench({c, "--help"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string usage = r.out.substr(0, r.out.find("\n\n"));
    const std::string table = r.out.substr(r.out.find("\noptions:\n"));
    std::size_t options = 0;
    for (std::size_t at = table.find("\n  -"); at != std::string::npos; at = table.find("\n  -", at + 1)) {
      const std::size_t start = at + 3, end = table.find_first_of(" \n", start);
      const std::string flag = table.substr(start, end - start);
      if (flag == "--help") continue;
      ++options;
      const std::size_t in_usage = usage.find(flag);
      EXPECT_TRUE(in_usage != std::string::npos && std::string(" ]\n").find(usage[in_usage + flag.size()]) != std::string::npos)
          << flag << " missing from: " << usage;
    }
    EXPECT_GT(options, 0u);
  }
  const ProcessResult serve = run_hilbench({"serve", "--help"});
  EXPECT_NE(serve.out.find("[--link PATH | --attach TTY | --tcp HOST:PORT | --rfc2217 HOST:PORT]"), std::string::npos) << serve.out;
  EXPECT_EQ(run_hilbench({"sim", "--help"}).out.rfind("usage: hilbench sim --plant NAME --input FILE.csv [--dt S]", 0), 0u);
}

TEST(CliPlants, ListsPresetsOnePerLine) {
  const ProcessResult r = run_hilbench({"plants"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("aeroshield ", 0), 0u) << r.out;
  const ProcessResult show = run_hilbench({"plants", "--show", "aeroshield"});
  EXPECT_NE(show.out.find("motor_tau_s"), std::string::npos);
}

}  // namespace
}  // namespace hilbench::test
