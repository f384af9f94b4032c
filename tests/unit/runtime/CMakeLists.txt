function(barsim_add_runtime_test name)
  barsim_add_unit_test(${name})
  target_link_libraries(${name} PRIVATE barsim_runtime)
  # DDS in unit tests: the project's loopback config, one domain id per test.
  target_compile_definitions(${name} PRIVATE BARSIM_LOOPBACK_CONFIG="${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml"
                                             BARSIM_FASTDDS_LOOPBACK_CONFIG="${PROJECT_SOURCE_DIR}/config/fastdds-loopback.xml")
endfunction()

barsim_add_runtime_test(test_messages)
barsim_add_runtime_test(test_middleware)
barsim_add_runtime_test(test_interop)
barsim_add_runtime_test(test_seam)
barsim_add_runtime_test(test_peers)
barsim_add_runtime_test(test_topics)
barsim_add_runtime_test(test_vehicle_roster)
barsim_add_runtime_test(test_recording_buffer)
barsim_add_runtime_test(test_latency_histogram)
barsim_add_runtime_test(test_event_ledger)
barsim_add_runtime_test(test_watchdog)
barsim_add_runtime_test(test_command_admission)
barsim_add_runtime_test(test_lockstep_gate)
barsim_add_runtime_test(test_lifecycle)

add_subdirectory(cyclone)
