#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace hilbench {

// The fixtures directory (plant presets, protocol layouts, scenarios): $HILBENCH_FIXTURES if set, else
// PREFIX/share/hilbench/fixtures beside an installed PREFIX/bin executable, else the source tree's
// fixtures/ recorded at configure time.
[[nodiscard]] std::filesystem::path fixtures_dir();

// A fixture named on the command line or in a file: a preset name (fixtures/FOLDER/NAME.json) or a path
// (anything with a '/' or ending in .json). `kind` words the errors: "unknown plant 'x' (presets: ...)".
struct FixtureFile {
  std::filesystem::path file;
  std::string name;  // the preset name, or the file's stem for a path
  bool preset = false;
};
[[nodiscard]] FixtureFile locate_fixture(const std::string& kind, const std::string& folder, const std::string& name_or_path);
// Preset names in fixtures/FOLDER, sorted.
[[nodiscard]] std::vector<std::string> preset_names(const std::string& folder);

}  // namespace hilbench
