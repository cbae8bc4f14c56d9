#pragma once
#include <filesystem>

namespace hilbench {

// The fixtures directory (plant presets, protocol layouts, scenarios): $HILBENCH_FIXTURES if set, else the
// source tree's fixtures/ recorded at configure time.
[[nodiscard]] std::filesystem::path fixtures_dir();

}  // namespace hilbench
