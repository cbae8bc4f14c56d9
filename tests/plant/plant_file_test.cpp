// A bad plant file names the file, the key and what was expected; unknown keys are never ignored.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/config_error.hpp"
#include "core/fixtures_path.hpp"
#include "plant/plant_definition.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

nlohmann::json preset_json() {
  std::ifstream in(fixtures_dir() / "plants" / "aeroshield.json");
  return nlohmann::json::parse(in);
}

std::string load_error(const TempDir& dir, const std::string& text) {
  const auto file = dir.write("plant.json", text);
  try {
    (void)load_plant(file.string());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlantFile, ShippedPresetLoads) {
  const PlantDefinition def = load_plant("aeroshield");
  EXPECT_EQ(def.model->model_name(), "aeroshield");
  EXPECT_DOUBLE_EQ(def.model->parameters().get("motor_tau_s"), 0.0922);
  EXPECT_EQ(def.device, "aeroshield");
}

// A name is a C string to the OS: "aeroshield.json\0x" (a JSON string may hold \u0000) used to open
// fixtures/plants/aeroshield.json, and an all-NUL name the plants directory itself (found by fuzz_control).
TEST(PlantFile, NameWithANulByteIsRefused) {
  for (const std::string& name : {std::string("aeroshield.json\0x", 17), std::string(4, '\0'), std::string("/tmp\0/x.json", 12)}) {
    try {
      (void)load_plant(name);
      ADD_FAILURE() << "loaded a plant named with a NUL byte";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), "plant name with a NUL byte: a file name cannot hold one");
    }
  }
}

TEST(PlantFile, SyntaxErrorNamesFileLineAndColumn) {
  TempDir dir;
  const std::string msg = load_error(dir, "{\n  \"model\": \"aeroshield\",\n  \"params\": {,}\n}\n");
  EXPECT_NE(msg.find("plant.json:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("invalid JSON"), std::string::npos) << msg;
}

TEST(PlantFile, MissingParameterIsNamed) {
  TempDir dir;
  auto j = preset_json();
  j["params"].erase("gravity_b");
  const std::string msg = load_error(dir, j.dump());
  EXPECT_NE(msg.find("plant.json: params.gravity_b: missing key"), std::string::npos) << msg;
}

// A structure term that is off by default (identify's model-structure study) may be left out: the file
// is the plant it was before the term existed. Given, it is validated like any parameter; a variant's
// own parameter (aeroshield-motor2's lead lag) is required as usual.
TEST(PlantFile, StructureTermsOffByDefaultMayBeOmitted) {
  TempDir dir;
  const PlantDefinition def = load_plant("aeroshield");
  EXPECT_FALSE(preset_json()["params"].contains("thrust_deadband_v"));
  EXPECT_EQ(def.model->parameters().get("thrust_deadband_v"), 0.0);
  EXPECT_EQ(def.model->parameters().get("thrust_exponent"), 2.0);
  EXPECT_EQ(def.model->parameters().get("motor_load_q"), 0.0);
  auto j = preset_json();
  j["params"]["thrust_deadband_v"] = 0.25;
  const PlantDefinition with = load_plant(dir.write("deadband.json", j.dump()).string());
  EXPECT_EQ(with.model->parameters().get("thrust_deadband_v"), 0.25);
  j["params"]["thrust_exponent"] = 7.0;
  EXPECT_NE(load_error(dir, j.dump()).find("params.thrust_exponent: expected in [1, 3]"), std::string::npos) << load_error(dir, j.dump());
  auto m2 = preset_json();
  m2["model"] = "aeroshield-motor2";
  EXPECT_NE(load_error(dir, m2.dump()).find("params.motor_tau2_s: missing key"), std::string::npos) << load_error(dir, m2.dump());
  m2["params"]["motor_tau2_s"] = 0.01;
  const PlantDefinition second = load_plant(dir.write("m2.json", m2.dump()).string());
  EXPECT_EQ(second.model->state_specs().size(), 4u);
  EXPECT_EQ(def.model->state_specs().size(), 3u);
}

TEST(PlantFile, MissingModelIsNamed) {
  TempDir dir;
  auto j = preset_json();
  j.erase("model");
  const std::string msg = load_error(dir, j.dump());
  EXPECT_NE(msg.find("plant.json: model: missing key"), std::string::npos) << msg;
}

TEST(PlantFile, WrongTypeIsNamed) {
  TempDir dir;
  auto j = preset_json();
  j["params"]["thrust_a"] = "23.09";
  const std::string msg = load_error(dir, j.dump());
  EXPECT_NE(msg.find("params.thrust_a: expected a number"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got a string"), std::string::npos) << msg;
}

TEST(PlantFile, NegativeInertiaIsRejected) {
  TempDir dir;
  auto j = preset_json();
  j["params"]["inertia_kg_m2"] = -1e-4;
  const std::string msg = load_error(dir, j.dump());
  EXPECT_NE(msg.find("params.inertia_kg_m2: expected >= 1e-09"), std::string::npos) << msg;
}

TEST(PlantFile, NegativeTimeConstantIsRejected) {
  TempDir dir;
  auto j = preset_json();
  j["params"]["motor_tau_s"] = -0.1;
  EXPECT_NE(load_error(dir, j.dump()).find("params.motor_tau_s: expected"), std::string::npos);
}

TEST(PlantFile, UnknownKeysAreErrors) {
  TempDir dir;
  auto top = preset_json();
  top["colour"] = "red";
  EXPECT_NE(load_error(dir, top.dump()).find("plant.json: colour: unknown key"), std::string::npos);
  auto param = preset_json();
  param["params"]["thrust_b"] = 1.0;
  const std::string msg = load_error(dir, param.dump());
  EXPECT_NE(msg.find("params.thrust_b: unknown parameter"), std::string::npos) << msg;
  auto integ = preset_json();
  integ["integrator"]["order"] = 3;
  EXPECT_NE(load_error(dir, integ.dump()).find("integrator.order: unknown key"), std::string::npos);
}

TEST(PlantFile, BadIntegratorValuesAreNamed) {
  TempDir dir;
  auto j = preset_json();
  j["integrator"]["method"] = "euler";
  EXPECT_NE(load_error(dir, j.dump()).find("integrator.method: expected \"cvode\", \"arkode\" or \"rk4\""), std::string::npos);
  j = preset_json();
  j["integrator"]["rtol"] = 0;
  EXPECT_NE(load_error(dir, j.dump()).find("integrator.rtol: expected a number > 0"), std::string::npos);
  // Found by fuzz_plant_file: a step of 1.9e-10 s was taken and a minute of CPU went to each simulated
  // second. Steps and step limits have a floor of 1 us, relative tolerances of 1e-14.
  for (const char* key : {"rk4_step_s", "max_step_s", "arkode_max_step_s"}) {
    j = preset_json();
    j["integrator"][key] = 1.922181674e-10;
    const std::string msg = load_error(dir, j.dump());
    EXPECT_NE(msg.find(std::string("integrator.") + key + ": expected a number >= 1e-06 (1 us, the MCU's clock resolution), got 1.922181674e-10"),
              std::string::npos) << msg;
    j["integrator"][key] = 1e-6;
    EXPECT_EQ(load_error(dir, j.dump()), "(no error)") << key;
  }
  j = preset_json();
  j["integrator"]["arkode_rtol"] = 1e-15;
  EXPECT_NE(load_error(dir, j.dump()).find("integrator.arkode_rtol: expected a number >= 1e-14"), std::string::npos);
}

TEST(PlantFile, UnknownModelAndPresetAreNamed) {
  TempDir dir;
  auto j = preset_json();
  j["model"] = "segway";
  EXPECT_NE(load_error(dir, j.dump()).find("unknown model \"segway\""), std::string::npos);
  try {
    (void)load_plant("segway");
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown plant 'segway' (presets: aeroshield"), std::string::npos) << e.what();
  }
}

TEST(PlantFile, TopLevelMustBeAnObject) {
  TempDir dir;
  EXPECT_NE(load_error(dir, "[1, 2]").find("expected a JSON object"), std::string::npos);
}

}  // namespace
}  // namespace hilbench::test
