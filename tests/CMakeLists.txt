include(GoogleTest)

add_library(hilbench_test_support STATIC support/run_process.cpp support/serve_process.cpp support/serial_host.cpp support/control_client.cpp
            support/tcp_client.cpp)
target_include_directories(hilbench_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hilbench_test_support PRIVATE
  HILBENCH_BINARY="$<TARGET_FILE:hilbench>" HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(hilbench_test_support PUBLIC hilbench_server nlohmann_json::nlohmann_json)
add_dependencies(hilbench_test_support hilbench)

# Labels (ctest -L / -LE), so a subset can run alone:
#   cpp       GoogleTest tests of the C++ code; the sanitizer pass runs exactly these
#   realtime  tests that close a loop against the wall clock; they run alone (RUN_SERIAL)
#   script    tests driven by another interpreter: python (pyserial, the Python client), octave, web
#             (node + chromium), firmware (AVR sketches in simavr, driven from Python)
#   AREA      the test executable's area (plant, serve, scenario, ...), from its name
#
# hilbench_label_discovered_tests(TARGET LABEL...): labels every test gtest_discover_tests finds in TARGET.
# (Its PROPERTIES option flattens a list value such as LABELS "a;b" into separate arguments, so the labels
# are set by a CTest include file that runs after the discovered list, <TARGET>_TESTS, is defined.)
function(hilbench_label_discovered_tests target)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${file} "if(${target}_TESTS)\n  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${ARGN}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()

# One test executable per area; each test is registered with CTest individually.
# hilbench_test(NAME SOURCES... [REAL_TIME]): REAL_TIME tests close a loop against the wall clock (a host
# at 100 Hz for 10 s); they run alone (RUN_SERIAL) so that -j2 neighbours cannot starve them.
function(hilbench_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "REAL_TIME" "" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE hilbench_server hilbench_plant hilbench_protocol hilbench_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  string(REGEX REPLACE "^test_" "" area ${name})
  if(arg_REAL_TIME)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
    hilbench_label_discovered_tests(${name} cpp realtime ${area})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
    hilbench_label_discovered_tests(${name} cpp ${area})
  endif()
endfunction()

hilbench_test(test_layering layering/layering_test.cpp)
hilbench_test(test_plant plant/aeroshield_physics_test.cpp plant/plant_file_test.cpp plant/integrator_test.cpp plant/as5600_test.cpp plant/scheduled_disturbance_test.cpp)
hilbench_test(test_cli cli/cli_errors_test.cpp cli/sim_command_test.cpp cli/ident_fit_test.cpp)
hilbench_test(test_protocol protocol/packet_layout_test.cpp protocol/packet_codec_test.cpp)
hilbench_test(test_transport transport/telnet_codec_test.cpp transport/rfc2217_server_test.cpp)
hilbench_test(test_mcu mcu/mcu_engine_test.cpp mcu/uart_lines_test.cpp mcu/jitter_spec_test.cpp mcu/uart_baud_mismatch_test.cpp)
hilbench_test(test_serve serve/serve_protocol_test.cpp serve/serve_bad_input_test.cpp serve/serve_modes_test.cpp serve/control_channel_test.cpp serve/fault_injection_test.cpp serve/memory_transport_test.cpp serve/encoder_motor_firmware_test.cpp serve/device_settings_test.cpp serve/rfc2217_bad_input_test.cpp)
# The serve protocol tests again, each against a seat of a four-seat mixed lab (serve/lab_as_serve.hpp):
# a lab's seat behaves exactly as `hilbench serve` does.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/serve/serve_protocol_test.cpp serve_protocol_tests REGEX "^TEST_F\\(ServeTest, ")
foreach(line ${serve_protocol_tests})
  string(REGEX REPLACE "^TEST_F\\(ServeTest, ([A-Za-z0-9_]+)\\).*" "\\1" case "${line}")
  foreach(seat s01 s02)
    add_test(NAME LabSeat.${seat}.${case} COMMAND test_serve --gtest_filter=ServeTest.${case})
    set_tests_properties(LabSeat.${seat}.${case} PROPERTIES ENVIRONMENT HILBENCH_SERVE_TESTS_AS_LAB=${seat} TIMEOUT 300 LABELS "cpp;lab")
  endforeach()
endforeach()
hilbench_test(test_furuta plant/furuta_seed000_test.cpp cli/linearize_lqr_test.cpp)
hilbench_test(test_furuta_seed001 plant/furuta_seed001_test.cpp)
hilbench_test(test_furuta_seed004 plant/furuta_seed004_test.cpp)
hilbench_test(test_rerun rerun/record_rerun_test.cpp)
hilbench_test(test_lab lab/lab_spec_test.cpp lab/lab_process_test.cpp)
hilbench_test(test_tap tap/tap_test.cpp tap/packet_framer_test.cpp)
hilbench_test(test_identify identify/identify_test.cpp identify/furuta_record_test.cpp identify/fit_plot_test.cpp identify/sensitivity_test.cpp)
hilbench_test(test_scenario scenario/scenario_cli_test.cpp scenario/metrics_test.cpp scenario/suite_shards_test.cpp)
hilbench_test(test_balboa plant/balboa_seed002_test.cpp serve/balboa_text_firmware_test.cpp serve/balboa_serve_test.cpp serve/balboa_rocky_host.cpp)
# The faults the bench survives (docs/reliability.md#faults-survived): killed hosts, a full disk and a
# killed server under --record, a crowd of control clients, a stalled dashboard page, a flooding host.
hilbench_test(test_reliability reliability/host_killed_test.cpp reliability/record_faults_test.cpp reliability/control_flood_test.cpp
              reliability/dashboard_stall_test.cpp reliability/pty_flood_test.cpp http/web_client.cpp)
hilbench_test(test_balance REAL_TIME serve/pty_balance_test.cpp serve/true_state_monitor.cpp serve/furuta_lqr_host.cpp serve/balboa_rocky_host.cpp)
target_link_libraries(test_balance PRIVATE hilbench_client)  # its PeriodicTimer

# A host written with real pyserial (Debian's python3-serial, for the system interpreter).
find_program(SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME PyserialHost.ExchangesPacketsOverPtyAndTcp
         COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/pyserial_host_test.py $<TARGET_FILE:hilbench>)
set_tests_properties(PyserialHost.ExchangesPacketsOverPtyAndTcp PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS "script;python")

# A unit's twin end to end: serve (a perturbed "real unit") <- tap <- the Python step-experiment host; identify; serve the twin.
add_test(NAME Twin.PerturbedUnitIdentifiedThroughTap
         COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/twin_e2e_test.py $<TARGET_FILE:hilbench>)
set_tests_properties(Twin.PerturbedUnitIdentifiedThroughTap PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS "script;python;identify")

# The web dashboard: its HTTP/WebSocket server (GoogleTest) and the page in a real headless browser
# (Debian chromium driven by playwright-core, installed from npm into the build tree by the test).
hilbench_test(test_http http/dashboard_http_test.cpp http/replay_test.cpp http/lab_dashboard_test.cpp http/web_client.cpp http/replay_process.cpp)
find_program(NODE_EXECUTABLE NAMES node nodejs)
if(NOT NODE_EXECUTABLE)
  set(NODE_EXECUTABLE node)  # the test then fails to start, saying so, rather than vanishing
endif()
foreach(web_test dashboard replay lab)
  add_test(NAME Web.${web_test}
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/${web_test}_test.mjs
                   --hilbench $<TARGET_FILE:hilbench> --work ${CMAKE_CURRENT_BINARY_DIR}/web --python ${SYSTEM_PYTHON3}
                   --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(Web.${web_test} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "script;web")
endforeach()

add_subdirectory(control_math)
add_subdirectory(clients)

# Benchmarks print numbers; they are built with the tests but not registered with CTest (and not in the
# sanitizer tree, whose timings would mean nothing).
if(HILBENCH_BENCHMARKS)
  add_executable(bench_timing bench/bench_timing.cpp http/web_client.cpp)
  target_link_libraries(bench_timing PRIVATE hilbench_server hilbench_plant hilbench_protocol hilbench_test_support)
  add_executable(bench_density bench/bench_density.cpp)
  target_link_libraries(bench_density PRIVATE hilbench_server hilbench_plant hilbench_protocol hilbench_test_support hilbench_control_math)
  add_executable(bench_soak bench/bench_soak.cpp http/web_client.cpp)
  target_link_libraries(bench_soak PRIVATE hilbench_server hilbench_plant hilbench_protocol hilbench_test_support)
  add_executable(bench_lockstep bench/bench_lockstep.cpp)
  target_link_libraries(bench_lockstep PRIVATE hilbench_server hilbench_plant hilbench_protocol hilbench_test_support)
endif()

# libFuzzer harnesses, one per input surface (HILBENCH_FUZZ: clang, the sanitizer tree).
if(HILBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()

# Unmodified AVR firmware in simavr (only when simavr and the AVR toolchain are installed).
add_subdirectory(firmware)

# Installing: cmake --install into a temporary prefix (used by an out-of-tree CMake project and run with no
# source tree behind it), the .deb from cpack, and pip's install of the Python client into a venv.
add_test(NAME Install.PrefixPackageAndPip COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.py
                                                  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Install.PrefixPackageAndPip PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS "script;install"
                     ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
