#include "shared_data.hpp"

#include <cstdlib>
#include <vector>

namespace hilbench {

std::optional<std::filesystem::path> find_shared_data(const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("HILBENCH_SHARED"); env != nullptr && *env != '\0') roots.emplace_back(env);
  roots.emplace_back(fs::path(HILBENCH_SOURCE_DIR) / ".." / "shared");
  for (const auto& root : roots) {
    const fs::path candidate = root / "data" / name;
    if (fs::exists(candidate)) return fs::weakly_canonical(candidate);
  }
  return std::nullopt;
}

}  // namespace hilbench
