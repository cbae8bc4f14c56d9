# Tests of clients/python against a real hilbench serve, with the system interpreter (Debian python3-serial).
# Exit 77 = skipped (pyserial missing). Each test starts its own servers in a temporary directory.
set(PYCLIENT_TESTS ${CMAKE_CURRENT_SOURCE_DIR})

function(hilbench_pyclient_test name script timeout)
  add_test(NAME PythonClient.${name}
           COMMAND ${SYSTEM_PYTHON3} ${PYCLIENT_TESTS}/${script} $<TARGET_FILE:hilbench> ${ARGN})
  # No __pycache__ in the source tree from a test run.
  set_tests_properties(PythonClient.${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77
                       ENVIRONMENT PYTHONDONTWRITEBYTECODE=1 LABELS "script;python")
endfunction()

# Acceptance: the PID example closes the loop on a pty in real time (3 steps x 6 s).
hilbench_pyclient_test(PidLoopSettlesOnPty test_pid_loop.py 150)

foreach(case no_server silent_port wrong_baud short_packet short_packet_from_start timeout stray_byte_shows_in_the_echo)
  hilbench_pyclient_test(Errors.${case} test_host_errors.py 90 HostErrors.test_${case})
endforeach()

hilbench_pyclient_test(TcpSocketUrl.HostApi test_tcp_socket_url.py 90 TcpSocketUrl.test_host_api_over_socket_url)
hilbench_pyclient_test(TcpSocketUrl.LoggerExample test_tcp_socket_url.py 90 TcpSocketUrl.test_logger_example_over_socket_url)
hilbench_pyclient_test(Layout test_layout.py 60)
foreach(case banner_boot_packet_and_a_thousand_exact_echoes a_speed_change_garbles_as_on_a_pty_and_baud_auto_follows_it
             dtr_raised_resets_and_a_host_that_keeps_it_low_gets_no_reset lockstep_boots_once_the_clients_open_is_done
             pid_example_settles_through_an_rfc2217_url)
  hilbench_pyclient_test(Rfc2217Url.${case} test_rfc2217_url.py 120 Rfc2217Url.test_${case})
endforeach()
foreach(case lockstep_pid_record_reruns_and_each_change_is_named real_clock_record_with_control_requests_reruns_identically)
  hilbench_pyclient_test(Rerun.${case} test_rerun.py 120 Rerun.test_${case})
endforeach()
# A lab: ten students' PID examples at once, each on its own seat of one `hilbench lab`.
hilbench_pyclient_test(Lab.TenSeatsTenPidClients test_lab.py 240)
