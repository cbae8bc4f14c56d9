# Unmodified AVR firmware in the loop: our sketches (clients/firmware) in simavr (`hilbench firmware`),
# driven by the real host clients. Registered only when simavr and the AVR toolchain are both present.
get_property(_hilbench_fw_included GLOBAL PROPERTY HILBENCH_AVR_FIRMWARE_INCLUDED)
if(NOT _hilbench_fw_included)
  add_subdirectory(${PROJECT_SOURCE_DIR}/clients/firmware ${PROJECT_BINARY_DIR}/clients/firmware)
endif()
if(NOT HILBENCH_SIMAVR OR NOT HILBENCH_AVR_FIRMWARE)
  message(STATUS "hilbench: firmware-in-the-loop tests not registered (need libsimavr-dev, gcc-avr, avr-libc, arduino-core-avr)")
  return()
endif()

# Script tests with the system interpreter (Debian python3-serial); exit 77 = skipped.
function(hilbench_firmware_test name script timeout)
  add_test(NAME Firmware.${name}
           COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:hilbench> ${HILBENCH_AVR_FIRMWARE_DIR} ${ARGN})
  set_tests_properties(Firmware.${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1
                       LABELS "script;firmware")
endfunction()

hilbench_firmware_test(DeviceSketch.BannerBootEcho test_device_sketch.py 90
                       DeviceSketch.test_banner_boot_packet_and_bit_exact_echo_in_real_time)
hilbench_firmware_test(DeviceSketch.RemoteHostOverRfc2217 test_device_sketch.py 90
                       DeviceSketch.test_a_remote_host_opens_the_firmware_over_rfc2217)
hilbench_firmware_test(DeviceSketch.BusAndWireTimingMatchTheSeed test_device_sketch.py 120
                       DeviceSketch.test_bus_and_wire_timing_match_the_seed_in_simulated_time)
hilbench_firmware_test(DeviceSketch.PidSettlesLikeServe test_device_sketch.py 200
                       DeviceSketch.test_pid_example_settles_in_lockstep_like_serve)
hilbench_firmware_test(Differential.ServeVsSketchInLockstep test_differential.py 200)
hilbench_firmware_test(ControllerSketch.ClosesLoopWithServe test_controller_sketch.py 120
                       ControllerSketch.test_controller_firmware_closes_the_loop_with_serve)
hilbench_firmware_test(ControllerSketch.ClosesLoopInProcessInLockstep test_controller_sketch.py 240
                       ControllerSketch.test_controller_firmware_closes_the_loop_with_an_in_process_device_in_lockstep)
foreach(case missing_file empty_file truncated_elf elf_of_another_machine hex_given_as_elf_and_elf_as_hex
        corrupt_and_truncated_hex wrong_mcu bad_options firmware_that_never_opens_the_uart_trips_the_watchdog
        hex_image_boots_like_the_elf)
  hilbench_firmware_test(BadInput.${case} test_bad_input.py 90 BadInput.test_${case})
endforeach()
# Issue 21: avr-gdb against simavr's stub, and the --vcd traces of firmware and serve.
hilbench_firmware_test(Debugging.GdbBreaksInLoopAndDetaches test_debugging.py 180
                       Gdb.test_breakpoint_in_loop_reads_known_variables_and_detaches)
hilbench_firmware_test(Debugging.VcdOfInProcessRunMatchesRecord test_debugging.py 120
                       Trace.test_two_second_in_process_run_matches_its_record)
hilbench_firmware_test(Debugging.VcdOfDeviceSketchPinsAndBuses test_debugging.py 120
                       Trace.test_device_sketch_pins_and_buses_on_one_clock)
hilbench_firmware_test(Debugging.VcdOfServeMatchesRecord test_debugging.py 120
                       Trace.test_serve_traces_the_modelled_device_against_its_record)
hilbench_firmware_test(Debugging.BadOptionsRefused test_debugging.py 90
                       BadInput.test_bad_debugging_options_are_refused_by_name)

# The Octave client's own test scripts (tests/clients/octave) against the sketch instead of serve.
find_program(OCTAVE_CLI_FOR_FIRMWARE NAMES octave-cli)
function(hilbench_firmware_octave_test name script)
  add_test(NAME Firmware.Octave.${name}
           COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_octave_firmware_test.py ${OCTAVE_CLI_FOR_FIRMWARE}
                   $<TARGET_FILE:hilbench> ${HILBENCH_AVR_FIRMWARE_DIR} ${PROJECT_SOURCE_DIR}/tests/clients/octave/${script} ${ARGN})
  set_tests_properties(Firmware.Octave.${name} PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1
                       LABELS "script;firmware;octave")
endfunction()
hilbench_firmware_octave_test(ExchangesAndDecodesPackets exchange_test.m)
# Issue 9 (a): the Octave PID example in lockstep against the sketch settles as it does against serve
# (the driver runs it against both and compares the angle traces the script writes).
hilbench_firmware_octave_test(PidSettlesInLockstepLikeServe pid_lockstep_test.m --clock lockstep --ts 0.02
                              --like-serve pid_lockstep.csv -- --clock lockstep --ts 0.02 --baud auto)
