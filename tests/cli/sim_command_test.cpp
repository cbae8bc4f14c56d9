// hilbench sim: the output format, and each kind of bad CSV named by its line.
#include <gtest/gtest.h>

#include <sstream>

#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

TEST(SimCommand, WritesHeaderAndOneRowPerInput) {
  TempDir dir;
  const auto in = dir.write("in.csv", "t,u_vrms,note\n0,0,a\n0.01,3.7,b\n0.02,3.7,c\n");
  const ProcessResult r = run_hilbench({"sim", "--plant", "aeroshield", "--input", in.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header, "t,theta_rad,omega_rad_s,motor_v,u_vrms");
  std::string row;
  int count = 0;
  while (std::getline(lines, row)) ++count;
  EXPECT_EQ(count, 3);
}

TEST(SimCommand, OutFileAndDtAreHonoured) {
  TempDir dir;
  const auto in = dir.write("in.csv", "u_vrms\n3\n3\n3\n");
  const auto out = dir / "out.csv";
  const ProcessResult r = run_hilbench({"sim", "--input", in.string(), "--dt", "0.5", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::ifstream file(out);
  std::string header, row0, row1, row2;
  std::getline(file, header);
  std::getline(file, row0);
  std::getline(file, row1);
  std::getline(file, row2);
  EXPECT_EQ(row0.rfind("0,0,0,0,3", 0), 0u) << row0;  // starts at rest
  EXPECT_EQ(row2.rfind("1,", 0), 0u) << row2;          // t = 2 * 0.5
}

struct BadCsv {
  const char* name;
  const char* text;
  const char* message;
  friend void PrintTo(const BadCsv& c, std::ostream* os) { *os << c.name; }
};

class SimBadCsv : public ::testing::TestWithParam<BadCsv> {};

TEST_P(SimBadCsv, NamesTheProblem) {
  TempDir dir;
  const auto in = dir.write("in.csv", GetParam().text);
  const ProcessResult r = run_hilbench({"sim", "--input", in.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimBadCsv,
    ::testing::Values(BadCsv{"missing_column", "t,u\n0,1\n", "in.csv:1: missing column 'u_vrms' (header has: t, u)"},
                      BadCsv{"non_numeric", "u_vrms\n1\n2\nabc\n", "in.csv:4: column 'u_vrms': 'abc' is not a finite number"},
                      BadCsv{"nan", "t,u_vrms\n0,1\n1,nan\n", "in.csv:3: column 'u_vrms': 'nan' is not a finite number"},
                      BadCsv{"inf", "u_vrms\ninf\n", "in.csv:2: column 'u_vrms': 'inf' is not a finite number"},
                      BadCsv{"empty_cell", "t,u_vrms\n0,\n", "in.csv:2: column 'u_vrms': '' is not a finite number"},
                      BadCsv{"ragged", "t,u_vrms\n0,1\n1\n", "in.csv:3: expected 2 columns as in the header, got 1"},
                      BadCsv{"empty_file", "", "in.csv: empty file"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hilbench::test
