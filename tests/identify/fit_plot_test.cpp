// hilbench identify --plot: a PNG of the measured and simulated outputs of the fit and validation data,
// drawn by the project's gnuplot figure writer; without gnuplot the fit stands and the report says why.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

namespace fs = std::filesystem;

bool gnuplot_on_path() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && ::access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

// A 12 s simulated AeroShield run of steps, fitted on its first 8 s and validated on the rest.
fs::path simulated_run(const fs::path& dir) {
  std::ofstream input(dir / "input.csv");
  input << "u_vrms\n";
  for (int k = 0; k < 1200; ++k) input << (k / 150 % 2 == 0 ? 1.2 : 2.2) << "\n";
  input.close();
  const fs::path run = dir / "run.csv";
  const ProcessResult sim = run_hilbench({"sim", "--plant", "aeroshield", "--input", (dir / "input.csv").string(), "--dt", "0.01", "--out", run.string()});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  return run;
}

std::vector<std::string> identify_args(const fs::path& run, const fs::path& png, const fs::path& preset) {
  return {"identify", "--plant", "aeroshield", "--data", run.string() + "@0:8", "--validate", run.string() + "@8:", "--measured", "theta_rad=theta_rad",
          "--params", "thrust_a,gravity_b", "--starts", "1", "--plot", png.string(), "--out", preset.string()};
}

TEST(IdentifyPlot, WritesThePngOfFitAndValidationData) {
  if (!gnuplot_on_path()) GTEST_SKIP() << "no gnuplot on PATH (Debian gnuplot-nox)";
  TempDir dir;
  const fs::path run = simulated_run(dir.path());
  const fs::path png = dir / "fit.png";
  const ProcessResult r = run_hilbench(identify_args(run, png, dir / "twin.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["plot"], png.string()) << report.dump();
  EXPECT_FALSE(report.contains("plot_note"));
  std::ifstream file(png, std::ios::binary);
  std::string magic(8, '\0');
  ASSERT_TRUE(file.read(magic.data(), 8));
  EXPECT_EQ(magic, "\x89PNG\r\n\x1a\n");
  EXPECT_GT(fs::file_size(png), 5000u);
  // Both data sets are drawn: one panel each (the script names them), curves from the data file.
  std::ifstream script(dir / "fit.plot.gp");
  const std::string gp((std::istreambuf_iterator<char>(script)), std::istreambuf_iterator<char>());
  EXPECT_NE(gp.find("set title 'fit: run.csv@0:8 theta_rad, "), std::string::npos) << gp;
  EXPECT_NE(gp.find("set title 'validate: run.csv@8: theta_rad, "), std::string::npos) << gp;
  std::ifstream data(dir / "fit.plot.csv");
  std::string header;
  std::getline(data, header);
  EXPECT_EQ(header, "fit_t_s,fit_measured_theta_rad,fit_simulated_theta_rad,validate_t_s,validate_measured_theta_rad,validate_simulated_theta_rad");
}

TEST(IdentifyPlot, WithoutGnuplotTheFitStandsAndTheReportSaysWhy) {
  TempDir dir;
  const fs::path run = simulated_run(dir.path());
  const fs::path png = dir / "fit.png";
  std::vector<std::string> argv{"/usr/bin/env", "PATH=" + (dir / "empty").string(), hilbench_binary()};
  const auto args = identify_args(run, png, dir / "twin.json");
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult r = run_process(argv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  ASSERT_TRUE(report.contains("plot_note")) << report.dump();
  EXPECT_NE(report["plot_note"].get<std::string>().find("gnuplot not found"), std::string::npos) << report["plot_note"];
  EXPECT_NE(r.err.find("hilbench identify: no plot"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
  EXPECT_TRUE(fs::exists(dir / "twin.json"));  // the preset is written all the same
  EXPECT_TRUE(fs::exists(dir / "fit.plot.gp"));  // and the script, to draw elsewhere
}

TEST(IdentifyPlot, AnUnwritablePlaceIsANoteNotACrash) {
  TempDir dir;
  const fs::path run = simulated_run(dir.path());
  const ProcessResult r = run_hilbench(identify_args(run, dir / "no" / "such" / "dir" / "fit.png", dir / "twin.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  ASSERT_TRUE(report.contains("plot_note")) << report.dump();
  EXPECT_NE(report["plot_note"].get<std::string>().find("cannot write"), std::string::npos) << report["plot_note"];
}

}  // namespace
}  // namespace hilbench::test
