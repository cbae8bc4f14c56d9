# `hilbench firmware`: runs unmodified AVR firmware in simavr (Debian libsimavr-dev), wired to a plant.
# Optional: without simavr the subcommand does not exist and everything else builds as before.
find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
find_library(SIMAVR_LIBRARY simavr)
if(NOT SIMAVR_INCLUDE_DIR OR NOT SIMAVR_LIBRARY)
  message(STATUS "hilbench: 'hilbench firmware' not built (needs libsimavr-dev)")
  set(HILBENCH_SIMAVR OFF CACHE INTERNAL "")
  return()
endif()
set(HILBENCH_SIMAVR ON CACHE INTERNAL "")

# The boards around the simulated MCU, one file per device kind, each registering itself
# (SimavrBoardRegistry): a new board is a new *_board.cpp, found without editing this list.
file(GLOB HILBENCH_SIMAVR_BOARDS CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *_board.cpp)

add_library(hilbench_firmware OBJECT
  avr_image.cpp
  avr_machine.cpp
  as5600_twi_slave.cpp
  avr_twi_master.cpp
  uart_bridge.cpp
  inprocess_device.cpp
  uart_frame_timing.cpp
  gdb_stub.cpp
  twi_line_trace.cpp
  pwm_pin_trace.cpp
  firmware_trace.cpp
  ${HILBENCH_SIMAVR_BOARDS}
  simulation_pacer.cpp
  firmware_runner.cpp
  firmware_command.cpp  # the subcommand exists only where simavr does
)
# SYSTEM: simavr's own headers are not -Wpedantic clean; ours are.
target_include_directories(hilbench_firmware SYSTEM PRIVATE ${SIMAVR_INCLUDE_DIR})
# libsimavr.so brings its own libelf dependency.
target_link_libraries(hilbench_firmware PUBLIC hilbench_server ${SIMAVR_LIBRARY})
target_link_libraries(hilbench PRIVATE hilbench_firmware)
