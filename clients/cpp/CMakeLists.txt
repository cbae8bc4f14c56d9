# The C++ host client library, reference controllers and example programs.
#
# hilbench_controllers: PID, discrete LQR (ZOH + DARE, optional integrator), energy swing-up, the Balboa
#   report's balancing sketch (balboa_rocky_*); Eigen only,
#   no I/O and no transport, so the scenario runner can drive them in-process.
# hilbench_client: AeroShieldHost over a serial tty (termios, any baud) or TCP, plus the reference-step
#   experiment the examples and tests share. The non-standard-speed termios2 code is the server's own (hilbench_termios).
add_library(hilbench_controllers STATIC
  controllers/filtered_derivative.cpp
  controllers/pid.cpp
  controllers/aeroshield_pid_tuning.cpp
  controllers/zoh.cpp
  controllers/dare.cpp
  controllers/lqr.cpp
  controllers/swing_up.cpp
  controllers/balboa_rocky_host.cpp
)
target_include_directories(hilbench_controllers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hilbench_controllers PUBLIC Eigen3::Eigen)

add_library(hilbench_client STATIC
  byte_stream.cpp
  aeroshield_packet.cpp
  aeroshield_host.cpp
  periodic_timer.cpp
  step_metrics.cpp
  pid_steps.cpp
)
target_include_directories(hilbench_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hilbench_client PUBLIC hilbench_controllers PRIVATE hilbench_termios)

foreach(example aeroshield_pid aeroshield_step)
  add_executable(${example} examples/${example}.cpp examples/example_args.cpp)
  target_link_libraries(${example} PRIVATE hilbench_client)
endforeach()
