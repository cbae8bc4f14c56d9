# The server side: command line, subcommands, and (from the MCU issue on) transports and the MCU emulation.
add_library(hilbench_server OBJECT
  cli/options.cpp
  cli/command.cpp
  util/csv_table.cpp
  util/shared_data.cpp
  util/fit_metrics.cpp
  commands/input_sequence.cpp
  commands/sim_command.cpp
  commands/plants_command.cpp
  commands/fit_command.cpp
  commands/bench_integrators.cpp
)
target_include_directories(hilbench_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(hilbench_server PRIVATE HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(hilbench_server PUBLIC hilbench_plant Threads::Threads)

add_executable(hilbench main.cpp)
target_link_libraries(hilbench PRIVATE hilbench_server hilbench_plant)
set_target_properties(hilbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
