# The distributed runtime: the topics, the nodes' protocol pieces and what
# every node shares, on the middleware interface (middleware.hpp); its
# implementations are in cyclone/ and fastdds/.
add_subdirectory(cyclone)
add_subdirectory(fastdds)

# --version (runtime/version.hpp): the project's version, and the git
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
configure_file(version_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_library(barsim_runtime
  command_admission.cpp
  command_line.cpp
  command_statistics.cpp
  event_ledger.cpp
  event_reports.cpp
  freeze_watch.cpp
  help_page.cpp
  latency_histogram.cpp
  lifecycle.cpp
  lockstep_gate.cpp
  main_support.cpp
  messages.cpp
  middleware.cpp
  security.cpp
  node.cpp
  peers.cpp
  realtime.cpp
  run_close.cpp
  run_identity.cpp
  run_lobby.cpp
  signals.cpp
  topics.cpp
  trajectory_batcher.cpp
  vehicle_description.cpp
  vehicle_roster.cpp
  version.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp
  watchdog.cpp
)
target_include_directories(barsim_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_runtime PUBLIC barsim_core Threads::Threads
                                     PRIVATE barsim_cyclone barsim_fastdds CLI11::CLI11 OpenSSL::Crypto barsim_warnings)
# The loopback configurations of a program run from the build tree.
target_compile_definitions(barsim_runtime PRIVATE BARSIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
