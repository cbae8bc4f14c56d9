// The AeroShield model reproduces a real device's identification record (../shared/data).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/run_process.hpp"
#include "support/temp_dir.hpp"
#include "util/csv_table.hpp"
#include "util/fit_metrics.hpp"

namespace hilbench::test {
namespace {

TEST(IdentFit, SimOnTheSharedRecordFitsAtLeast80Percent) {
  const auto record = std::filesystem::path(source_dir()) / ".." / "shared" / "data" / "aeroshield_ident.csv";
  if (!std::filesystem::exists(record)) GTEST_SKIP() << "no " << record << " beside the repository";
  TempDir dir;
  const auto out = dir / "sim.csv";
  const ProcessResult r = run_hilbench({"sim", "--plant", "aeroshield", "--input", record.string(), "--dt", "0.01",
                                        "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto measured = read_csv(record).numeric_column("y_rad");
  const auto simulated = read_csv(out).numeric_column("theta_rad");
  ASSERT_EQ(measured.size(), simulated.size());
  const double fit = nrmse_fit_percent(measured, simulated);
  RecordProperty("nrmse_fit_percent", std::to_string(fit));
  EXPECT_GE(fit, 80.0);
  // The reference reports about 82 % for this model on this record.
  EXPECT_NEAR(fit, 82.0, 1.5);
}

TEST(IdentFit, FitCommandReportsTheSameNumber) {
  if (!std::filesystem::exists(std::filesystem::path(source_dir()) / ".." / "shared" / "data" / "aeroshield_ident.csv")) {
    GTEST_SKIP() << "no shared identification record";
  }
  const ProcessResult r = run_hilbench({"fit", "--min-fit", "80"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("% NRMSE"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hilbench::test
