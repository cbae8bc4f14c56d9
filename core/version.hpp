#pragma once
// Which hilbench this is: the project version and the source revision the build was configured from
// (`git describe`; "unknown" outside a checkout). Packet records carry both, so a rerun on another
// machine can say when the recording bench was a different build.
#include <string>

namespace hilbench {

[[nodiscard]] const char* hilbench_version();   // "0.1.0"
[[nodiscard]] const char* hilbench_revision();  // "327625f", "327625f-dirty" or "unknown"

}  // namespace hilbench
