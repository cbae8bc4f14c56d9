# Tests of clients/matlab run by GNU Octave (octave-cli + instrument-control) against a real
# hilbench serve. run_octave_test.py starts and stops the server around each script; without
# octave-cli the tests are still registered and report SKIP (exit 77).
find_program(OCTAVE_CLI NAMES octave-cli)
find_program(SYSTEM_PYTHON3_FOR_OCTAVE NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

set(octave_driver ${CMAKE_CURRENT_SOURCE_DIR}/run_octave_test.py)

# name, script, then the driver's own options and `-- serve args` if not the default --baud auto.
function(octave_client_test name script)
  add_test(NAME OctaveClient.${name}
           COMMAND ${SYSTEM_PYTHON3_FOR_OCTAVE} ${octave_driver} ${OCTAVE_CLI} $<TARGET_FILE:hilbench>
                   ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  # No __pycache__ in the source tree (the driver imports tests/support/hilbench_process.py).
  set_tests_properties(OctaveClient.${name} PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1 LABELS "script;octave")
endfunction()

octave_client_test(PidLoopSettlesAndEchoesEveryCommand pid_closed_loop_test.m)
octave_client_test(ExchangesAndDecodesPackets exchange_test.m)
octave_client_test(StepResponseExampleLogsCsv step_response_log_test.m)
octave_client_test(NoBannerIsAnError no_banner_test.m --silent-pty -- --baud 250000)
octave_client_test(ShortPacketIsAnError short_packet_test.m -- --baud auto --control 127.0.0.1:0)
octave_client_test(TimeoutIsAnError timeout_test.m -- --baud auto --fault rx_drop:p=1)
# pid_angle.m with paced = false: 18 simulated seconds in about a second of wall time.
octave_client_test(PidSettlesInLockstep pid_lockstep_test.m -- --clock lockstep --ts 0.02 --baud auto)
# The same example over the network: AeroShieldHost('tcp://...') with tcpclient against serve --tcp.
octave_client_test(PidLoopSettlesOverTcp pid_tcp_test.m --tcp -- --baud 250000)
