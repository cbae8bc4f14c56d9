# The C++ host client library and its example programs.
#
# hilbench_client: AeroShieldHost over a serial tty (termios, any baud) or TCP, plus the reference-step
#   experiment the examples and tests share. Its controllers are control_math's (shared with the bench), its
#   non-standard-speed termios2 code core's (shared with the server).
add_library(hilbench_client STATIC
  byte_stream.cpp
  aeroshield_packet.cpp
  aeroshield_host.cpp
  periodic_timer.cpp
  step_metrics.cpp
  pid_steps.cpp
)
target_include_directories(hilbench_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/hilbench/client>)
# find_package(hilbench) gives it as hilbench::client.
set_target_properties(hilbench_client PROPERTIES EXPORT_NAME client)
target_link_libraries(hilbench_client PUBLIC hilbench_control_math PRIVATE hilbench_core)

foreach(example aeroshield_pid aeroshield_step)
  add_executable(${example} examples/${example}.cpp examples/example_args.cpp)
  target_link_libraries(${example} PRIVATE hilbench_client)
endforeach()
