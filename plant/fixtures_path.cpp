#include "fixtures_path.hpp"

#include <cstdlib>

#ifndef HILBENCH_FIXTURES_DIR
#error "HILBENCH_FIXTURES_DIR must be defined by the build"
#endif

namespace hilbench {

std::filesystem::path fixtures_dir() {
  if (const char* env = std::getenv("HILBENCH_FIXTURES"); env != nullptr && *env != '\0') return env;
  return HILBENCH_FIXTURES_DIR;
}

}  // namespace hilbench
