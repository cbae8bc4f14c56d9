// hilbench identify: output-error fits, their report and preset, and every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/random_source.hpp"
#include "support/run_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

namespace fs = std::filesystem;

fs::path write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
  return file;
}

// An amplitude-modulated pseudo-random binary input like the shared record's: levels held 0.3..1.5 s.
std::string aprbs_input(std::size_t rows, std::uint64_t seed) {
  RandomSource rng(seed);
  std::string csv = "u_vrms\n";
  double level = 0.0;
  for (std::size_t k = 0, hold = 0; k < rows; ++k, --hold) {
    if (hold == 0) {
      level = rng.uniform(0.6, 2.6);
      hold = static_cast<std::size_t>(rng.uniform(30, 150));
    }
    csv += std::to_string(level) + "\n";
  }
  return csv;
}

fs::path perturbed_preset(const fs::path& dir, const std::map<std::string, double>& factors) {
  nlohmann::json preset = nlohmann::json::parse(std::ifstream(fs::path(source_dir()) / "fixtures" / "plants" / "aeroshield.json"));
  for (const auto& [name, factor] : factors) preset["params"][name] = preset["params"][name].get<double>() * factor;
  const fs::path file = dir / "unit.json";
  std::ofstream(file) << preset.dump(2);
  return file;
}

nlohmann::json identify(const std::vector<std::string>& args, std::string* err = nullptr) {
  std::vector<std::string> all{"identify"};
  all.insert(all.end(), args.begin(), args.end());
  const ProcessResult r = run_hilbench(all);
  if (err != nullptr) *err = r.err;
  if (r.exit_code != 0) return {{"exit_code", r.exit_code}, {"err", r.err}};
  return nlohmann::json::parse(r.out);
}

double param(const nlohmann::json& report, const std::string& name, const char* key = "value") {
  for (const auto& p : report["params"]) {
    if (p["name"] == name) return p[key].is_null() ? NAN : p[key].get<double>();
  }
  return NAN;
}

TEST(Identify, RecoversAPerturbedUnitFromASimulatedCsvAndWritesAServablePreset) {
  TempDir dir;
  const std::map<std::string, double> factors{{"thrust_a", 1.2}, {"gravity_b", 0.85}, {"viscous_c", 1.2}, {"coulomb_f", 0.85}, {"motor_tau_s", 1.2}};
  const fs::path unit = perturbed_preset(dir.path(), factors);
  const fs::path input = write_text(dir / "input.csv", aprbs_input(3000, 7));
  const fs::path run = dir / "run.csv";
  ASSERT_EQ(run_hilbench({"sim", "--plant", unit.string(), "--input", input.string(), "--dt", "0.01", "--out", run.string()}).exit_code, 0);
  const fs::path twin = dir / "twin.json";
  const nlohmann::json report = identify({"--plant", "aeroshield", "--data", run.string(), "--measured", "theta_rad=theta_rad",
                                          "--validate", run.string() + "@20:", "--out", twin.string()});
  ASSERT_FALSE(report.contains("exit_code")) << report.dump();
  const nlohmann::json base = nlohmann::json::parse(std::ifstream(fs::path(source_dir()) / "fixtures" / "plants" / "aeroshield.json"));
  for (const auto& [name, factor] : factors) {
    const double truth = base["params"][name].get<double>() * factor;
    EXPECT_NEAR(param(report, name), truth, 1e-3 * truth) << name;
    EXPECT_GT(param(report, name, "std_error"), 0.0) << name;
  }
  EXPECT_GT(report["fit_percent"].get<double>(), 99.0);
  EXPECT_GT(report["validation_fit_percent"].get<double>(), 99.0);
  EXPECT_EQ(report["starts"].size(), 4u);
  // The Jacobian is the model's forward sensitivities (the AeroShield has them, the preset is RK4).
  EXPECT_EQ(report["gradient"], "sensitivity");
  EXPECT_FALSE(report.contains("gradient_note"));
  EXPECT_GT(report["sensitivity_simulations"].get<int>(), 0);
  EXPECT_EQ(report["correlation"]["matrix"].size(), report["params"].size());
  EXPECT_TRUE(report.contains("iterations") && report.contains("wall_s"));
  // The preset names its base and is taken by the offline tools as any preset.
  const nlohmann::json preset = nlohmann::json::parse(std::ifstream(twin));
  EXPECT_EQ(preset["base"], "aeroshield");
  const ProcessResult fit = run_hilbench({"fit", "--plant", twin.string(), "--record", run.string(), "--measured", "theta_rad", "--min-fit", "99"});
  EXPECT_EQ(fit.exit_code, 0) << fit.out << fit.err;
}

// The shipped preset is the output-error optimum of the shared real record: identify started from it
// (and from a drawn start) comes back to it, every parameter within a tenth of its standard error. Two
// starts, not the default four: the other two add nothing here (one ends at the same cost, one at a local
// cost 4.7 times higher) and took 58 % of the run, which under the sanitizers is a minute of CPU more (a
// sensitivity run costs about 20 plain runs there, 3 in the optimised build); docs/identify.md has the
// four-start run.
TEST(Identify, TheSharedRealRecordReproducesTodaysPresetWithinItsStandardErrors) {
  const fs::path record = fs::path(source_dir()) / ".." / "shared" / "data" / "aeroshield_ident.csv";
  if (!fs::exists(record)) GTEST_SKIP() << "no " << record << " beside the repository";
  const nlohmann::json report = identify({"--plant", "aeroshield", "--data", record.string(), "--starts", "2"});
  ASSERT_FALSE(report.contains("exit_code")) << report.dump();
  const nlohmann::json base = nlohmann::json::parse(std::ifstream(fs::path(source_dir()) / "fixtures" / "plants" / "aeroshield.json"));
  for (const auto& p : report["params"]) {
    const double preset = base["params"][p["name"].get<std::string>()].get<double>();
    EXPECT_NEAR(p["value"].get<double>(), preset, 0.1 * p["std_error"].get<double>()) << p["name"];
  }
  EXPECT_NEAR(report["fit_percent"].get<double>(), 82.2, 0.1);
  EXPECT_EQ(report["gradient"], "sensitivity");
}

// The shipped twin preset aeroshield-deadband is the optimum of the same record with the structure the
// cross-validation chose (docs/identify.md): started at it, the seven-parameter fit stays there and
// scores 89.54 %, seven points above the report's preset. One start: it begins at the answer.
TEST(Identify, TheDeadbandPresetIsTheSharedRecordsOptimumWithTheChosenStructure) {
  const fs::path record = fs::path(source_dir()) / ".." / "shared" / "data" / "aeroshield_ident.csv";
  if (!fs::exists(record)) GTEST_SKIP() << "no " << record << " beside the repository";
  const nlohmann::json report = identify({"--plant", "aeroshield-deadband", "--data", record.string(), "--starts", "1", "--params",
                                          "thrust_a,gravity_b,gravity_offset_e,viscous_c,coulomb_f,motor_tau_s,thrust_deadband_v"});
  ASSERT_FALSE(report.contains("exit_code")) << report.dump();
  const nlohmann::json preset =
      nlohmann::json::parse(std::ifstream(fs::path(source_dir()) / "fixtures" / "plants" / "aeroshield-deadband.json"));
  EXPECT_EQ(preset["base"], "aeroshield");
  for (const auto& p : report["params"]) {
    const double shipped = preset["params"][p["name"].get<std::string>()].get<double>();
    EXPECT_NEAR(p["value"].get<double>(), shipped, 0.1 * p["std_error"].get<double>()) << p["name"];
  }
  EXPECT_NEAR(report["fit_percent"].get<double>(), 89.54, 0.05);
}

// --gradient: central differences on request; sensitivities where the plant cannot carry them is an
// error naming why, and auto falls back saying why.
TEST(Identify, GradientChoiceIsReportedAndAnUnavailableOneIsSaid) {
  TempDir dir;
  const fs::path input = write_text(dir / "input.csv", aprbs_input(600, 3));
  const fs::path run = dir / "run.csv";
  ASSERT_EQ(run_hilbench({"sim", "--plant", "aeroshield", "--input", input.string(), "--dt", "0.01", "--out", run.string()}).exit_code, 0);
  const std::vector<std::string> base{"--plant", "aeroshield", "--data", run.string(), "--measured", "theta_rad=theta_rad", "--starts", "1"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const nlohmann::json central = identify(with({"--params", "thrust_a,viscous_c", "--gradient", "central-difference"}));
  ASSERT_FALSE(central.contains("exit_code")) << central.dump();
  EXPECT_EQ(central["gradient"], "central-difference");
  EXPECT_EQ(central["gradient_note"], "--gradient central-difference");
  EXPECT_EQ(central["sensitivity_simulations"], 0);
  // A parameter only a jump depends on: auto falls back and says why; --gradient sensitivity refuses.
  const nlohmann::json fallback = identify(with({"--params", "thrust_a,stopper_restitution"}));
  ASSERT_FALSE(fallback.contains("exit_code")) << fallback.dump();
  EXPECT_EQ(fallback["gradient"], "central-difference");
  EXPECT_NE(fallback["gradient_note"].get<std::string>().find("does not differentiate stopper_restitution"), std::string::npos) << fallback.dump();
  std::string err;
  EXPECT_EQ(identify(with({"--params", "thrust_a,stopper_restitution", "--gradient", "sensitivity"}), &err)["exit_code"], 2);
  EXPECT_NE(err.find("--gradient sensitivity: the model aeroshield does not differentiate stopper_restitution"), std::string::npos) << err;
  EXPECT_EQ(identify(with({"--params", "thrust_a", "--gradient", "exact"}), &err)["exit_code"], 2);
  EXPECT_NE(err.find("--gradient exact: expected auto, sensitivity or central-difference"), std::string::npos) << err;
}

TEST(Identify, MissingColumnsAreNamed) {
  TempDir dir;
  const fs::path file = write_text(dir / "bad.csv", "time,angle\n0,0\n0.01,0\n");
  std::string err;
  const auto r = identify({"--plant", "aeroshield", "--data", file.string()}, &err);
  EXPECT_EQ(r["exit_code"], 2);
  EXPECT_NE(err.find("bad.csv: no input column 'u_vrms'"), std::string::npos) << err;
  const fs::path no_output = write_text(dir / "noout.csv", "u_vrms\n1\n1\n");
  identify({"--plant", "aeroshield", "--data", no_output.string()}, &err);
  EXPECT_NE(err.find("noout.csv: no measured column"), std::string::npos) << err;
}

TEST(Identify, TooShortIsSaid) {
  TempDir dir;
  std::string csv = "y_rad,u_vrms\n";
  for (int i = 0; i < 30; ++i) csv += "0," + std::to_string(1.0 + (i % 7) * 0.2) + "\n";
  const fs::path file = write_text(dir / "short.csv", csv);
  std::string err;
  EXPECT_EQ(identify({"--plant", "aeroshield", "--data", file.string()}, &err)["exit_code"], 2);
  EXPECT_NE(err.find("short.csv: 30 samples; identify needs at least 60 to fit 6 parameters"), std::string::npos) << err;
}

TEST(Identify, ConstantInputNamesTheUnidentifiableParameters) {
  TempDir dir;
  std::string csv = "y_rad,u_vrms\n";
  for (int i = 0; i < 500; ++i) csv += "0,0\n";
  const fs::path file = write_text(dir / "flat.csv", csv);
  std::string err;
  EXPECT_EQ(identify({"--plant", "aeroshield", "--data", file.string()}, &err)["exit_code"], 2);
  EXPECT_NE(err.find("not identifiable from"), std::string::npos) << err;
  for (const char* name : {"thrust_a", "gravity_b", "viscous_c", "coulomb_f", "motor_tau_s"}) EXPECT_NE(err.find(name), std::string::npos) << name << ": " << err;
  EXPECT_NE(err.find("the input is constant"), std::string::npos) << err;
}

TEST(Identify, UnknownParameterIsNamed) {
  TempDir dir;
  const fs::path file = write_text(dir / "in.csv", "y_rad,u_vrms\n0,1\n");
  std::string err;
  EXPECT_EQ(identify({"--plant", "aeroshield", "--data", file.string(), "--params", "thrust_a,propeller_pitch"}, &err)["exit_code"], 2);
  EXPECT_NE(err.find("has no parameter 'propeller_pitch'"), std::string::npos) << err;
}

TEST(Identify, BoundsThatExcludeTheStartAreSaid) {
  TempDir dir;
  const fs::path file = write_text(dir / "in.csv", "y_rad,u_vrms\n0,1\n");
  std::string err;
  EXPECT_EQ(identify({"--plant", "aeroshield", "--data", file.string(), "--bounds", "thrust_a=30:40"}, &err)["exit_code"], 2);
  EXPECT_NE(err.find("the bounds of thrust_a [30, 40] exclude its start 23.09"), std::string::npos) << err;
  identify({"--plant", "aeroshield", "--data", file.string(), "--bounds", "thrust_a=-1:40"}, &err);
  EXPECT_NE(err.find("within the schema's"), std::string::npos) << err;
}

}  // namespace
}  // namespace hilbench::test
