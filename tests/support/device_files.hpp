#pragma once
// A preset's files copied and edited in a temporary directory, for tests of what a changed file does:
// a plant file whose "device" is a copy of its device file, whose "protocol" is a copy of its protocol
// file, each JSON as the test edits it. Returns the plant file's path (what --plant takes).
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/fixtures_path.hpp"
#include "temp_dir.hpp"

namespace hilbench::test {

struct EditedFiles {
  std::function<void(nlohmann::json&)> plant = [](nlohmann::json&) {};
  std::function<void(nlohmann::json&)> device = [](nlohmann::json&) {};
  std::function<void(nlohmann::json&)> protocol = [](nlohmann::json&) {};
};

inline std::string edited_preset(const TempDir& dir, const std::string& preset, const EditedFiles& edit) {
  const auto read = [](const std::filesystem::path& file) {
    nlohmann::json j;
    std::ifstream(file) >> j;
    return j;
  };
  nlohmann::json plant = read(locate_fixture("plant", "plants", preset).file);
  nlohmann::json device = read(locate_fixture("device", "devices", plant.at("device").get<std::string>()).file);
  nlohmann::json protocol = read(locate_fixture("protocol", "protocols", device.at("protocol").get<std::string>()).file);
  edit.protocol(protocol);
  std::ofstream(dir / "protocol.json") << protocol.dump(2);
  device["protocol"] = (dir / "protocol.json").string();
  edit.device(device);
  std::ofstream(dir / "device.json") << device.dump(2);
  plant["device"] = (dir / "device.json").string();
  edit.plant(plant);
  std::ofstream(dir / "plant.json") << plant.dump(2);
  return (dir / "plant.json").string();
}

}  // namespace hilbench::test
