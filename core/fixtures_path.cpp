#include "core/fixtures_path.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/config_error.hpp"
#include "core/text.hpp"

#ifndef HILBENCH_FIXTURES_DIR
#error "HILBENCH_FIXTURES_DIR must be defined by the build"
#endif

namespace hilbench {

namespace {

// PREFIX/share/hilbench/fixtures beside an installed PREFIX/bin/hilbench (`cmake --install`, the .deb), so
// an installed bench needs no source tree; empty for a binary in a build tree.
std::filesystem::path installed_fixtures() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "hilbench" / "fixtures";
  return std::filesystem::is_directory(dir, ec) ? dir : std::filesystem::path{};
}

}  // namespace

std::filesystem::path fixtures_dir() {
  if (const char* env = std::getenv("HILBENCH_FIXTURES"); env != nullptr && *env != '\0') return env;
  static const std::filesystem::path installed = installed_fixtures();
  if (!installed.empty()) return installed;
  return HILBENCH_FIXTURES_DIR;
}

std::vector<std::string> preset_names(const std::string& folder) {
  std::vector<std::string> names;
  const std::filesystem::path dir = fixtures_dir() / folder;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

FixtureFile locate_fixture(const std::string& kind, const std::string& folder, const std::string& name_or_path) {
  // The OS sees a name only up to a NUL byte (a JSON string may hold one): "x\0y" would open "x".
  if (name_or_path.find('\0') != std::string::npos) throw ConfigError(kind + " name with a NUL byte: a file name cannot hold one");
  const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                               (name_or_path.size() > 5 && name_or_path.ends_with(".json"));
  if (looks_like_path) {
    const std::filesystem::path file(name_or_path);
    if (!std::filesystem::exists(file)) throw ConfigError(name_or_path + ": " + kind + " file not found");
    return {file, file.stem().string(), false};
  }
  const std::filesystem::path file = fixtures_dir() / folder / (name_or_path + ".json");
  if (!std::filesystem::exists(file)) {
    const std::string known = join(preset_names(folder));
    throw ConfigError("unknown " + kind + " '" + name_or_path + "' (presets: " + (known.empty() ? "none" : known) +
                      "; or give a path to a " + kind + " .json)");
  }
  return {file, name_or_path, true};
}

}  // namespace hilbench
