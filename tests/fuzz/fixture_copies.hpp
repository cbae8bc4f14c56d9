#pragma once
// Shipped plant and device files copied into the scratch directory with one reference redirected to a
// file beside them, so that an input written there (a device file, a protocol file) is loaded through the
// same chain serve loads a preset through: plant file -> device file -> protocol file.
#include <array>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/fixtures_path.hpp"
#include "fuzz_support.hpp"

namespace hilbench::fuzz {

// A plant preset of each device (aeroshield, balboa, balboa-text, furuta) and the device it names.
inline constexpr std::array<const char*, 4> kDevicePlants = {"aeroshield", "balboa-seed002", "balboa-seed002-firmware", "furuta-seed000"};

// fixtures/FOLDER/NAME.json with `key` set to `value`, written to the scratch directory as AS.
inline std::filesystem::path copy_fixture(const std::string& folder, const std::string& name, const std::string& key,
                                          const std::string& value, const std::string& as) {
  std::ifstream in(fixtures_dir() / folder / (name + ".json"));
  nlohmann::json j = nlohmann::json::parse(in);
  j[key] = value;
  return Scratch::instance().write(as, j.dump(2));
}

// The preset's device name, from the plant file.
inline std::string device_of(const std::string& plant) {
  std::ifstream in(fixtures_dir() / "plants" / (plant + ".json"));
  return nlohmann::json::parse(in).at("device").get<std::string>();
}

}  // namespace hilbench::fuzz
