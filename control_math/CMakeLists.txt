# Control mathematics and reference controllers, used by the bench (scenario hosts, the Balboa sketch's
# own law, `hilbench lqr`) and by the host clients alike: Riccati equations (CARE, DARE) with one way to
# fail, zero-order-hold discretisation, continuous and discrete LQR, PID with a filtered derivative,
# energy swing-up, the Balboa report's balancing law. Eigen only: no I/O, no plant, no bytes.
add_library(hilbench_control_math STATIC
  riccati.cpp
  care.cpp
  dare.cpp
  zoh.cpp
  eigenvalues.cpp
  continuous_lqr.cpp
  discrete_lqr.cpp
  filtered_derivative.cpp
  pid.cpp
  aeroshield_pid_tuning.cpp
  swing_up.cpp
  balboa_rocky_host.cpp
)
target_include_directories(hilbench_control_math PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..> $<INSTALL_INTERFACE:include/hilbench>)
# find_package(hilbench) gives it as hilbench::controllers.
set_target_properties(hilbench_control_math PROPERTIES EXPORT_NAME controllers)
target_link_libraries(hilbench_control_math PUBLIC hilbench_core Eigen3::Eigen)
