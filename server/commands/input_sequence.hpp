#pragma once
// Reads a model's inputs from CSV columns named as the model's inputs (u_vrms for the AeroShield).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plant/plant_model.hpp"

namespace hilbench {

[[nodiscard]] std::vector<std::vector<double>> read_input_sequence(const std::filesystem::path& file,
                                                                   const PlantModel& model);

// The record a command replays: --record if given, else the shared AeroShield identification record
// (../shared/data/aeroshield_ident.csv); ConfigError if neither exists.
[[nodiscard]] std::filesystem::path record_or_shared_ident(const std::optional<std::string>& record_option);

}  // namespace hilbench
