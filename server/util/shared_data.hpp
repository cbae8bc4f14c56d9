#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace hilbench {

// ../shared/data/NAME beside the repository (or under $HILBENCH_SHARED/data): reference records that are
// read in place and never copied into the repository. Empty if the file is absent.
[[nodiscard]] std::optional<std::filesystem::path> find_shared_data(const std::string& name);

}  // namespace hilbench
