#pragma once
// The serve tests' server as one seat of a lab: a lab file with four mixed seats (two AeroShields, a
// Furuta, a Balboa), the seat under test on the test's own link DIR/dev.tty and given the test's serve
// flags as seat keys; the others on links of their own beside it. A flag with no seat key fails the
// test rather than being dropped.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/temp_dir.hpp"

namespace hilbench::test {

inline std::filesystem::path lab_file_for(const TempDir& dir, const std::string& seat, const std::vector<std::string>& serve_flags) {
  nlohmann::json seats = nlohmann::json::array();
  const std::vector<std::pair<std::string, std::string>> mixed{{"s01", "aeroshield"}, {"f01", "furuta-seed000"}, {"s02", "aeroshield"}, {"b01", "balboa-seed002"}};
  for (const auto& [name, plant] : mixed) {
    nlohmann::json j = {{"name", name}, {"plant", plant}, {"boot_ms", 50}, {"seed", 1}};
    j["link"] = (dir / (name == seat ? std::string("dev.tty") : name + ".tty")).string();
    if (name == seat) {
      for (std::size_t i = 0; i < serve_flags.size(); i += 2) {
        const std::string& flag = serve_flags[i];
        if (i + 1 >= serve_flags.size()) throw std::invalid_argument("lab seat: flag without a value: " + flag);
        const std::string& value = serve_flags[i + 1];
        if (flag == "--record") {
          j["record"] = value;
        } else if (flag == "--micros-start") {
          j["micros_start"] = std::stoull(value);
        } else {
          throw std::invalid_argument("lab seat: no seat key for serve's " + flag);
        }
      }
    }
    seats.push_back(j);
  }
  const auto file = dir / "lab.json";
  std::ofstream(file) << nlohmann::json{{"seats", seats}}.dump(2);
  return file;
}

}  // namespace hilbench::test
