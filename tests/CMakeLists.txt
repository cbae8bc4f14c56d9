include(GoogleTest)

add_library(hilbench_test_support STATIC support/run_process.cpp)
target_include_directories(hilbench_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hilbench_test_support PRIVATE
  HILBENCH_BINARY="$<TARGET_FILE:hilbench>" HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hilbench_test_support hilbench)

# One test executable per area; each test is registered with CTest individually.
function(hilbench_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hilbench_server hilbench_plant hilbench_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

hilbench_test(test_plant plant/aeroshield_physics_test.cpp plant/plant_file_test.cpp plant/integrator_test.cpp)
hilbench_test(test_cli cli/cli_errors_test.cpp cli/sim_command_test.cpp cli/ident_fit_test.cpp)
