# The server side: command line, subcommands, MCU emulation, transports and the real-time release thread.

# The dashboard's page (http/web/*) is compiled into the binary, so the page always matches the server.
set(HILBENCH_WEB_FILES index.html app.js style.css lab.html lab.js)
set(HILBENCH_WEB_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
list(TRANSFORM HILBENCH_WEB_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/http/web/ OUTPUT_VARIABLE HILBENCH_WEB_PATHS)
add_custom_command(
  OUTPUT ${HILBENCH_WEB_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${HILBENCH_WEB_ASSETS_CPP} "-DFILES=${HILBENCH_WEB_FILES}"
          -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/http/web -P ${CMAKE_CURRENT_SOURCE_DIR}/http/embed_assets.cmake
  DEPENDS ${HILBENCH_WEB_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/http/embed_assets.cmake
  COMMENT "Embedding the dashboard's page (server/http/web)"
  VERBATIM)

# The protocol-level firmwares, one file per kind, each registering itself (FirmwareRegistry): a new
# device's firmware is a new file here, found without editing this list.
file(GLOB HILBENCH_EMULATED_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} emulated/*.cpp)

add_library(hilbench_server OBJECT
  cli/options.cpp
  cli/command.cpp
  util/csv_table.cpp
  util/shared_data.cpp
  util/fit_metrics.cpp
  util/quantiles.cpp

  mcu/uart_lines.cpp
  mcu/uart_baud_mismatch.cpp
  mcu/mcu_engine.cpp
  mcu/packet_recorder.cpp
  trace/vcd_writer.cpp
  trace/plant_trace.cpp
  trace/modelled_device_trace.cpp
  serve/serve_trace.cpp
  device/device_options.cpp
  device/device_spec.cpp
  device/device.cpp
  device/record_header.cpp
  rerun/record_file.cpp
  rerun/record_rerun.cpp
  lab/lab_spec.cpp
  lab/lab_session.cpp
  ${HILBENCH_EMULATED_SOURCES}
  realtime/realtime_thread.cpp
  realtime/tx_scheduler.cpp
  realtime/release_service.cpp
  transport/host_port.cpp
  transport/pty_open_watcher.cpp
  transport/pty_transport.cpp
  transport/tty_transport.cpp
  transport/tcp_transport.cpp
  transport/telnet_codec.cpp
  transport/rfc2217_server.cpp
  transport/memory_transport.cpp
  serve/bench_clock.cpp
  serve/host_line.cpp
  serve/wire_faults.cpp
  serve/control_commands.cpp
  serve/serve_session.cpp
  control/control_dispatch.cpp
  control/control_server.cpp
  serve/serve_dashboard.cpp
  http/dashboard_server.cpp
  http/http_session.cpp
  http/websocket_session.cpp
  http/replay_source.cpp
  ${HILBENCH_WEB_ASSETS_CPP}
  faults/fault_set.cpp
  commands/input_sequence.cpp
  commands/sim_command.cpp
  commands/plants_command.cpp
  commands/devices_command.cpp
  commands/linearized_plant.cpp
  commands/linearize_command.cpp
  commands/lqr_command.cpp
  commands/fit_command.cpp
  commands/bench_integrators.cpp
  commands/integrator_bench_runs.cpp
  commands/integrator_bench_measure.cpp
  commands/serve_command.cpp
  scenario/scenario_file.cpp
  scenario/trace.cpp
  scenario/signal_catalog.cpp
  scenario/metrics.cpp
  scenario/measurements.cpp
  scenario/controllers/pid_host.cpp
  scenario/controllers/open_loop_host.cpp
  scenario/controllers/lqr_gain.cpp
  scenario/controllers/lqr_host.cpp
  scenario/controllers/swingup_host.cpp
  scenario/controllers/balboa_rocky_host.cpp
  scenario/scenario_runner.cpp
  scenario/scenario_host.cpp
  scenario/inprocess_host.cpp
  scenario/external_host.cpp
  scenario/listening_host.cpp
  scenario/junit_writer.cpp
  scenario/suite_shards.cpp
  scenario/junit_merge.cpp
  scenario/plot_writer.cpp
  scenario/run_outputs.cpp
  commands/run_command.cpp
  commands/suite_command.cpp
  commands/junit_merge_command.cpp
  commands/replay_command.cpp
  commands/rerun_command.cpp
  commands/lab_command.cpp
  # A unit's twin: the serial-line tap and identification (listed last so the unity batches above are unchanged).
  identify/ident_experiment.cpp
  identify/record_experiment.cpp
  identify/bounded_parameter.cpp
  identify/output_error.cpp
  identify/output_error_fit.cpp
  identify/fit_plot.cpp
  util/gnuplot_figure.cpp
  commands/identify_command.cpp
  tap/packet_framer.cpp
  tap/tap_session.cpp
  commands/tap_command.cpp
)
target_include_directories(hilbench_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(hilbench_server PRIVATE HILBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(hilbench_server PUBLIC hilbench_core hilbench_control_math hilbench_plant hilbench_protocol Boost::boost Threads::Threads)

add_executable(hilbench main.cpp)
target_link_libraries(hilbench PRIVATE hilbench_server hilbench_plant hilbench_protocol)
set_target_properties(hilbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# `hilbench firmware`: AVR firmware in simavr, only when libsimavr-dev is installed (server/firmware/).
add_subdirectory(simavr)
