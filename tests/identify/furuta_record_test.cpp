// The Furuta presets are identified like the AeroShield, from the encoder counts of a packet record: a
// synthetic "real unit" (a scenario run of furuta-seed000 with some identifiable parameters perturbed,
// hanging at boot as a real rig does, driven by a seeded open-loop voltage sequence) writes record.csv;
// `identify --plant furuta-seed000` on it must give the unit's values back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/random_source.hpp"
#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json preset_params() {
  return nlohmann::json::parse(std::ifstream(fs::path(source_dir()) / "fixtures" / "plants" / "furuta-seed000.json"))["params"];
}

// Voltage steps of random sign, 0.3..0.8 V, held 0.1..0.4 s: the arm turns both ways through its
// Coulomb friction (22/14 mN m against 9..25 mN m of motor torque) and the pendulum swings tens of
// degrees, so friction in both directions, the torque constant and the pendulum damping all show. Larger
// steps swing the pendulum over the top, where the run turns chaotic and output error has many minima.
nlohmann::json open_loop_schedule(double duration_s, std::uint64_t seed) {
  RandomSource rng(seed);
  nlohmann::json schedule = nlohmann::json::array();
  for (double t = 0.0; t < duration_s; t += 0.01 * std::round(rng.uniform(10, 40))) {
    const double sign = rng.uniform01() < 0.5 ? -1.0 : 1.0;
    schedule.push_back({t, sign * rng.uniform(0.3, 0.8)});
  }
  return schedule;
}

// A packet record's rows of the last boot (after its header line; '#' lines skipped), by column name.
struct RecordRows {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::vector<double> numbers(const std::string& name) const {
    const auto at = std::find(header.begin(), header.end(), name);
    EXPECT_NE(at, header.end()) << name;
    std::vector<double> out;
    if (at == header.end()) return out;
    for (const auto& row : rows) out.push_back(std::stod(row[static_cast<std::size_t>(at - header.begin())]));
    return out;
  }
};

RecordRows last_boot_rows(const fs::path& file) {
  RecordRows r;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string c; std::getline(cells_in, c, ',');) cells.push_back(c);
    if (r.header.empty()) {
      r.header = cells;
      continue;
    }
    if (cells.size() > 1 && cells[1] == "1") r.rows.clear();  // a boot packet starts the last boot again
    r.rows.push_back(cells);
  }
  return r;
}

double nrmse_fit(const std::vector<double>& measured, const std::vector<double>& simulated) {
  double mean = 0.0;
  for (double m : measured) mean += m / static_cast<double>(measured.size());
  double err = 0.0, spread = 0.0;
  for (std::size_t k = 0; k < measured.size(); ++k) {
    err += (measured[k] - simulated[k]) * (measured[k] - simulated[k]);
    spread += (measured[k] - mean) * (measured[k] - mean);
  }
  return 100.0 * (1.0 - std::sqrt(err / spread));
}

TEST(IdentifyFuruta, RecoversAPerturbedUnitFromItsEncoderRecord) {
  TempDir dir;
  const std::map<std::string, double> factors{{"torque_constant_nm_per_a", 1.10}, {"arm_coulomb_forward_nm", 0.85},
                                              {"arm_coulomb_reverse_nm", 1.15}, {"pendulum_viscous", 1.20},
                                              {"arm_viscous_reverse", 1.20}, {"pendulum_coulomb_nm", 0.85}};
  const nlohmann::json base = preset_params();
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [name, factor] : factors) overrides[name] = base[name].get<double>() * factor;
  const nlohmann::json scenario = {
      {"name", "furuta-unit-identification-run"},
      {"description", "a perturbed seed 000 unit, hanging at boot, driven open loop"},
      {"plant", "furuta-seed000"},
      {"overrides", {{"params", overrides}}},
      {"boot_state", {{"alpha", std::numbers::pi}}},
      {"duration_s", 20},
      {"controller", {{"type", "open_loop"}, {"period_s", 0.01}, {"command", open_loop_schedule(20.0, 19)}}},
      {"assert", {{{"signal", "theta"}, {"metric", "max_abs"}, {"above", 0.1}}}}};
  const fs::path file = dir / "unit.json";
  std::ofstream(file) << scenario.dump(2);
  const ProcessResult run = run_hilbench({"run", file.string(), "--out", (dir / "run").string(), "--no-plot"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path record = dir / "run" / "record.csv";
  ASSERT_TRUE(fs::exists(record));

  const fs::path twin = dir / "twin.json";
  const ProcessResult r = run_hilbench({"identify", "--plant", "furuta-seed000", "--data", record.string(), "--out", twin.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  // The default parameters are the schema's identifiable ones: the six friction terms and Kt.
  ASSERT_EQ(report["params"].size(), 7u) << report.dump();
  for (const auto& p : report["params"]) {
    const std::string name = p["name"];
    const double truth = base[name].get<double>() * (factors.contains(name) ? factors.at(name) : 1.0);
    // Kt and the Coulomb levels set the arm's whole motion: 0.005 % is the largest miss measured, 0.1 %
    // asked. The viscous terms (about 1e-4 of the Coulomb torque at these speeds) and the pendulum's
    // friction (a few µN m) move the counts by fractions of a count, where the encoder's quantisation is
    // the noise: their standard errors are 0.3..4 %, the largest miss measured is the arm's forward
    // viscous term, -6.1 % (1.5 standard errors); each is asked within 3 standard errors and 10 %.
    const double value = p["value"].get<double>(), se = p["std_error"].get<double>();
    const bool strong = name == "torque_constant_nm_per_a" || name == "arm_coulomb_forward_nm" || name == "arm_coulomb_reverse_nm";
    EXPECT_NEAR(value, truth, (strong ? 1e-3 : 0.1) * truth) << name;
    EXPECT_NEAR(value, truth, 3.0 * se) << name;
    EXPECT_GT(se, 0.0) << name;
  }
  EXPECT_GT(report["fit_percent"].get<double>(), 99.0);
  const nlohmann::json preset = nlohmann::json::parse(std::ifstream(twin));
  EXPECT_EQ(preset["base"], "furuta-seed000");
  EXPECT_EQ(preset["model"], "furuta-seed000");

  // The identified preset drives a scenario: the same run on the twin reproduces the unit's record.
  nlohmann::json replay = scenario;
  replay.erase("overrides");
  replay["plant"] = twin.string();
  std::ofstream(dir / "twin_run.json") << replay.dump(2);
  const ProcessResult again = run_hilbench({"run", (dir / "twin_run.json").string(), "--out", (dir / "twin_run").string(), "--no-plot"});
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  const RecordRows unit_rows = last_boot_rows(record), twin_rows = last_boot_rows(dir / "twin_run" / "record.csv");
  ASSERT_EQ(unit_rows.rows.size(), twin_rows.rows.size());
  for (const char* counts : {"theta_counts", "alpha_counts"}) {
    const double fit = nrmse_fit(unit_rows.numbers(counts), twin_rows.numbers(counts));
    EXPECT_GT(fit, 99.0) << counts;
  }
}

// The counts of a record are the shaft angles from where the MCU booted, in the middle of their count:
// the reader's angles stay within half a count of the truth the serve record carries beside them.
TEST(IdentifyFuruta, EncoderCountsReadBackWithinHalfACount) {
  TempDir dir;
  const nlohmann::json scenario = {
      {"name", "furuta-counts"},
      {"description", "counts against the true angles"},
      {"plant", "furuta-seed000"},
      {"boot_state", {{"alpha", std::numbers::pi}}},
      {"duration_s", 5},
      {"controller", {{"type", "open_loop"}, {"period_s", 0.01}, {"command", open_loop_schedule(5.0, 3)}}},
      {"assert", {{{"signal", "theta"}, {"metric", "max_abs"}, {"above", 0.01}}}}};
  std::ofstream(dir / "counts.json") << scenario.dump(2);
  ASSERT_EQ(run_hilbench({"run", (dir / "counts.json").string(), "--out", (dir / "run").string(), "--no-plot"}).exit_code, 0);
  const fs::path png = dir / "fit.png";
  const ProcessResult r = run_hilbench({"identify", "--plant", "furuta-seed000", "--data", (dir / "run" / "record.csv").string(),
                                        "--params", "torque_constant_nm_per_a", "--starts", "1", "--max-iterations", "1", "--plot", png.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The plot's data file has the measured angles in model units, sample by sample.
  std::ifstream plotted(fs::path(png).replace_extension(".plot.csv"));
  ASSERT_TRUE(plotted);
  std::string line;
  std::getline(plotted, line);
  ASSERT_EQ(line, "fit_t_s,fit_measured_theta_rad,fit_simulated_theta_rad,fit_measured_alpha_rad,fit_simulated_alpha_rad");
  const RecordRows rows = last_boot_rows(dir / "run" / "record.csv");
  const std::vector<double> theta = rows.numbers("theta_rad_true"), alpha = rows.numbers("alpha_rad_true");
  ASSERT_EQ(alpha.size(), rows.rows.size());
  std::size_t k = 0;
  double worst_theta = 0.0, worst_alpha = 0.0;
  for (; k < alpha.size() && std::getline(plotted, line); ++k) {
    double t = 0, th = 0, th_sim = 0, al = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &th, &th_sim, &al), 4) << line;
    worst_theta = std::max(worst_theta, std::abs(th - theta[k]) / (2 * std::numbers::pi / 8000));
    worst_alpha = std::max(worst_alpha, std::abs(al - alpha[k]) / (2 * std::numbers::pi / 4800));
  }
  EXPECT_EQ(k, alpha.size());
  EXPECT_GT(k, 400u);
  EXPECT_LE(worst_theta, 0.5 + 1e-6);
  EXPECT_LE(worst_alpha, 0.5 + 1e-6);
}

}  // namespace
}  // namespace hilbench::test
