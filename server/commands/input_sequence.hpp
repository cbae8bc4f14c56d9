#pragma once
// Reads a model's inputs from CSV columns named as the model's inputs (u_vrms for the AeroShield).
#include <filesystem>
#include <vector>

#include "plant/plant_model.hpp"

namespace hilbench {

[[nodiscard]] std::vector<std::vector<double>> read_input_sequence(const std::filesystem::path& file,
                                                                   const PlantModel& model);

}  // namespace hilbench
