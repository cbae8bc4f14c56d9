#include "version.hpp"

namespace hilbench {

const char* hilbench_version() { return HILBENCH_VERSION; }
const char* hilbench_revision() { return HILBENCH_REVISION; }

}  // namespace hilbench
