# Integration tests start the real programs (Python unittest, standard library only).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Each test file but the container test runs in a network namespace of its
# own (scripts/private-network.sh, as root): no other file's test, copy of
# the suite or DDS program on the machine shares its domains.
set(BARSIM_PRIVATE_NETWORK bash ${PROJECT_SOURCE_DIR}/scripts/private-network.sh)
set(BARSIM_TEST_ENVIRONMENT
    "BARSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};BARSIM_BIN_DIR=${PROJECT_BINARY_DIR}/bin;PYTHONDONTWRITEBYTECODE=1")

function(barsim_add_integration_test name)
  add_test(NAME ${name}
           COMMAND ${BARSIM_PRIVATE_NETWORK} ${Python3_EXECUTABLE} -m unittest -v ${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES
    LABELS integration
    TIMEOUT 900
    ENVIRONMENT "${BARSIM_TEST_ENVIRONMENT}")
endfunction()

barsim_add_integration_test(test_cli)
barsim_add_integration_test(test_new)
barsim_add_integration_test(test_distributed)
barsim_add_integration_test(test_experiment)
barsim_add_integration_test(test_plot)
barsim_add_integration_test(test_figures)
barsim_add_integration_test(test_animate)
barsim_add_integration_test(test_fastdds)
barsim_add_integration_test(test_shm)
barsim_add_integration_test(test_equilibria)
barsim_add_integration_test(test_map)
barsim_add_integration_test(test_campaign)
barsim_add_integration_test(test_campaign_plot)
barsim_add_integration_test(test_campaign_examples)
barsim_add_integration_test(test_analyze_verdicts)
barsim_add_integration_test(test_verdicts)
barsim_add_integration_test(test_slack_cables)
barsim_add_integration_test(test_wind_actuators)
barsim_add_integration_test(test_sensing)
barsim_add_integration_test(test_campaign_dask)

# Test tools (not installed, not part of barsim): a stray publisher for the
# fault tests and a late agent; the sanitizer subset does not run them.
if(NOT (BARSIM_SANITIZE AND BARSIM_SANITIZER_SUBSET))
  add_executable(barsim-inject inject/main.cpp)
  target_link_libraries(barsim-inject PRIVATE barsim_runtime barsim_warnings)
  # The reference agent answering late (test_distributed's realtime deadline).
  add_executable(barsim-late-agent late_agent/main.cpp)
  target_link_libraries(barsim-late-agent PRIVATE barsim_reference_law barsim_warnings)
endif()
barsim_add_integration_test(test_wire_input)
barsim_add_integration_test(test_lost_process)
barsim_add_integration_test(test_faults)
barsim_add_integration_test(test_integrity)
barsim_add_integration_test(test_stalled_process)
barsim_add_integration_test(test_memory)
barsim_add_integration_test(test_run_end)
barsim_add_integration_test(test_reliability_doc)
barsim_add_integration_test(test_doc_references)
barsim_add_integration_test(test_bridge_kit)
barsim_add_integration_test(test_security)
barsim_add_integration_test(test_hosts)
barsim_add_integration_test(test_isolation)
# test_mcap reads the MCAP files with npm's readers (tests/mcap_reader),
# installed into the build tree first, on the machine's network (npm ci
# fetches them from the registry; once, again when package-lock.json changes).
add_test(NAME mcap_reader_install
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mcap_reader/install.sh ${PROJECT_BINARY_DIR}/mcap_reader)
set_tests_properties(mcap_reader_install PROPERTIES LABELS integration TIMEOUT 600 FIXTURES_SETUP mcap_reader)
barsim_add_integration_test(test_mcap)
set_tests_properties(test_mcap PROPERTIES FIXTURES_REQUIRED mcap_reader)
if(BARSIM_BUILD_BENCHMARKS)
  barsim_add_integration_test(test_benchmark_tools)
endif()

# Under the sanitizers (the debug preset): a lockstep run of the five
# processes on each middleware, byte-identical to barsim sim (scripts/test.sh
# runs them).
if(BARSIM_SANITIZE)
  function(barsim_add_sanitized_run name case)
    add_test(NAME sanitized_${name} COMMAND ${BARSIM_PRIVATE_NETWORK} ${Python3_EXECUTABLE} -m unittest -v ${case}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(sanitized_${name} PROPERTIES
      LABELS sanitizer
      TIMEOUT 900
      ENVIRONMENT "${BARSIM_TEST_ENVIRONMENT}")
  endfunction()
  barsim_add_sanitized_run(lockstep_run test_distributed.LockstepTest.test_run_is_byte_identical_to_sim)
  barsim_add_sanitized_run(fastdds_run
    test_fastdds.SameTrajectoryTest.test_every_process_on_fastdds_gives_the_trajectory_of_sim)
endif()

# docker/ for real (podman serving the Docker API, the docker CLI and
# docker-compose): builds the image, so it runs alone, and on the machine's
# network, since the build fetches Debian's packages (its runs on the host
# network have run ids of their own).
add_test(NAME test_compose COMMAND ${Python3_EXECUTABLE} -m unittest -v test_compose
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_compose PROPERTIES LABELS "integration;container" RUN_SERIAL TRUE TIMEOUT 3000
  ENVIRONMENT "${BARSIM_TEST_ENVIRONMENT}")
