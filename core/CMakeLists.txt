# The bottom layer: project-wide helpers that every other layer may use and that use nothing of ours —
# the error type for user input, the one typed JSON reader, text helpers, bench time, the registry template,
# the fixtures directory, seeded random draws and their timing-distribution specs, and serial line settings (termios, shared by the server's transports and the C++
# host client).
add_library(hilbench_core STATIC
  json_reader.cpp
  text.cpp
  jitter_spec.cpp
  fixtures_path.cpp
  termios_speed.cpp
)
# Headers as "core/...": the repository root in the build tree, include/hilbench once installed.
target_include_directories(hilbench_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..> $<INSTALL_INTERFACE:include/hilbench>)
set_target_properties(hilbench_core PROPERTIES EXPORT_NAME core)
target_compile_definitions(hilbench_core PRIVATE HILBENCH_FIXTURES_DIR="${HILBENCH_FIXTURES_DIR}")
target_link_libraries(hilbench_core PUBLIC nlohmann_json::nlohmann_json)
# termios_speed.cpp includes <asm/termbits.h>, which cannot share a translation unit with <termios.h>.
set_source_files_properties(termios_speed.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
