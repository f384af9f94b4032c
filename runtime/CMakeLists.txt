# The distributed runtime in three layers (scripts/check-layers.py keeps
# them): protocol/ (the run's rules and vocabulary, no middleware),
# transport/ (the middleware interface, transport/middleware.hpp, and its
# implementations in transport/cyclone/ and transport/fastdds/) and process/
# (what every node process shares: its participant and event loop, options,
# signals, logs).
add_subdirectory(transport/cyclone)
add_subdirectory(transport/fastdds)

# --version (runtime/process/version.hpp): the project's version, and the git
# description of the source tree, taken when CMake configures the build (the
# presets' `cmake --preset X && cmake --build --preset X` configures each
# time). "" when the sources are no git checkout of their own: a tarball, or
# one unpacked inside another repository.
find_package(Git QUIET)
set(BARSIM_GIT_DESCRIPTION "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE git_top OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE git_failed ERROR_QUIET)
  file(REAL_PATH "${PROJECT_SOURCE_DIR}" source_dir)
  if(NOT git_failed AND git_top STREQUAL source_dir)
    execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE BARSIM_GIT_DESCRIPTION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
endif()
# Its own translation unit, outside the unity batches: a new description
# recompiles this file only.
configure_file(process/version_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_library(barsim_runtime
  protocol/cable_check.cpp
  protocol/command_admission.cpp
  protocol/command_statistics.cpp
  protocol/event_ledger.cpp
  protocol/latency_histogram.cpp
  protocol/lifecycle.cpp
  protocol/lockstep_gate.cpp
  protocol/messages.cpp
  protocol/peers.cpp
  protocol/run_identity.cpp
  protocol/run_lobby.cpp
  protocol/topics.cpp
  protocol/vehicle_description.cpp
  protocol/vehicle_roster.cpp
  protocol/watchdog.cpp
  transport/middleware.cpp
  transport/security.cpp
  process/command_line.cpp
  process/event_reports.cpp
  process/freeze_watch.cpp
  process/help_page.cpp
  process/main_support.cpp
  process/node.cpp
  process/node_options.cpp
  process/realtime.cpp
  process/run_close.cpp
  process/signals.cpp
  process/trajectory_batcher.cpp
  process/version.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp
)
target_include_directories(barsim_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_runtime PUBLIC barsim_core Threads::Threads
                                     PRIVATE barsim_cyclone barsim_fastdds CLI11::CLI11 OpenSSL::Crypto barsim_warnings)
# The loopback configurations of a program run from the build tree.
target_compile_definitions(barsim_runtime PRIVATE BARSIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
