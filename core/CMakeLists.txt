# The bottom layer: project-wide helpers that every other layer may use and that use nothing of ours —
# the error type for user input, the one typed JSON reader, text helpers, bench time, the registry template,
# the fixtures directory, seeded random draws and their timing-distribution specs, and serial line settings (termios, shared by the server's transports and the C++
# host client).
add_library(hilbench_core STATIC
  json_reader.cpp
  json_wire.cpp
  text.cpp
  jitter_spec.cpp
  fixtures_path.cpp
  termios_speed.cpp
  version.cpp
)
# Headers as "core/...": the repository root in the build tree, include/hilbench once installed.
target_include_directories(hilbench_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..> $<INSTALL_INTERFACE:include/hilbench>)
set_target_properties(hilbench_core PROPERTIES EXPORT_NAME core)
target_compile_definitions(hilbench_core PRIVATE HILBENCH_FIXTURES_DIR="${HILBENCH_FIXTURES_DIR}")
# The revision is read when the build is configured (a packet record names it; a rerun compares it).
execute_process(COMMAND git describe --always --dirty --abbrev=7 WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE HILBENCH_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE HILBENCH_GIT_RESULT)
if(NOT HILBENCH_GIT_RESULT EQUAL 0 OR HILBENCH_REVISION STREQUAL "")
  set(HILBENCH_REVISION "unknown")
endif()
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS
                            "HILBENCH_VERSION=\"${PROJECT_VERSION}\";HILBENCH_REVISION=\"${HILBENCH_REVISION}\""
                            SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(hilbench_core PUBLIC nlohmann_json::nlohmann_json)
# termios_speed.cpp includes <asm/termbits.h>, which cannot share a translation unit with <termios.h>.
set_source_files_properties(termios_speed.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
