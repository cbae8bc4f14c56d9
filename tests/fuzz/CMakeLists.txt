# libFuzzer harnesses, one per input surface (docs/reliability.md "Fuzzing"). Built only with HILBENCH_FUZZ
# (clang, in the sanitizer tree): every object there already carries libFuzzer's coverage
# instrumentation; a harness adds libFuzzer's main.
#
# Each harness is registered as a CTest entry Fuzz.<harness> (labels cpp;fuzz): it replays the checked-in
# corpus (corpus/<harness>/, every crash found so far included) and then fuzzes for
# HILBENCH_FUZZ_SECONDS with a fixed seed, so a regression is caught in the sanitizer pass of every CI run.
# `./hilbench.sh fuzz [SECONDS]` runs the same programs for longer and prints a table.

set(HILBENCH_FUZZ_SECONDS 3 CACHE STRING "Seconds each Fuzz.<harness> CTest entry fuzzes after replaying its corpus")

add_library(hilbench_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(hilbench_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(hilbench_fuzz_support PUBLIC hilbench_server)

# The list `./hilbench.sh fuzz` reads: one line per harness, "NAME EXECUTABLE CORPUS DICTIONARY|-".
set(HILBENCH_FUZZ_LIST ${CMAKE_CURRENT_BINARY_DIR}/harnesses.txt)
set(HILBENCH_FUZZ_LIST_LINES "")
add_custom_target(hilbench_fuzzers)

# hilbench_fuzzer(NAME [DICT FILE]): tests/fuzz/NAME.cpp, its corpus tests/fuzz/corpus/NAME/.
function(hilbench_fuzzer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "DICT" "")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hilbench_fuzz_support hilbench_server hilbench_plant hilbench_protocol)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(hilbench_fuzzers ${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(dict "-")
  if(arg_DICT)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${arg_DICT})
  endif()
  add_test(NAME Fuzz.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_harness.sh --fresh $<TARGET_FILE:${name}> ${corpus} ${dict}
                   ${CMAKE_CURRENT_BINARY_DIR}/ctest/${name} ${HILBENCH_FUZZ_SECONDS})
  set_tests_properties(Fuzz.${name} PROPERTIES LABELS "cpp;fuzz" TIMEOUT 300)
  set(HILBENCH_FUZZ_LIST_LINES "${HILBENCH_FUZZ_LIST_LINES}${name} $<TARGET_FILE:${name}> ${corpus} ${dict}\n" PARENT_SCOPE)
endfunction()

hilbench_fuzzer(fuzz_serial_rx)
hilbench_fuzzer(fuzz_control DICT dict/json.dict)
hilbench_fuzzer(fuzz_http DICT dict/http.dict)
hilbench_fuzzer(fuzz_websocket DICT dict/json.dict)
hilbench_fuzzer(fuzz_plant_file DICT dict/json.dict)
hilbench_fuzzer(fuzz_device_file DICT dict/json.dict)
hilbench_fuzzer(fuzz_protocol_file DICT dict/json.dict)
hilbench_fuzzer(fuzz_scenario_file DICT dict/json.dict)
hilbench_fuzzer(fuzz_lab_file DICT dict/json.dict)
hilbench_fuzzer(fuzz_sim_fit_csv DICT dict/csv.dict)
hilbench_fuzzer(fuzz_identify_csv DICT dict/csv.dict)
hilbench_fuzzer(fuzz_text_telemetry)
hilbench_fuzzer(fuzz_rfc2217 DICT dict/telnet.dict)
hilbench_fuzzer(fuzz_rerun_record DICT dict/csv.dict)

file(GENERATE OUTPUT ${HILBENCH_FUZZ_LIST} CONTENT "${HILBENCH_FUZZ_LIST_LINES}")
