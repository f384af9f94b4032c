# The distributed runtime: the topics, the nodes' protocol pieces and what
# every node shares, on the middleware interface (middleware.hpp); its
# implementations are in cyclone/ and fastdds/.
add_subdirectory(cyclone)
add_subdirectory(fastdds)
add_library(barsim_runtime
  command_admission.cpp
  command_line.cpp
  command_statistics.cpp
  event_ledger.cpp
  event_reports.cpp
  freeze_watch.cpp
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
  watchdog.cpp
)
target_include_directories(barsim_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_runtime PUBLIC barsim_core Threads::Threads
                                     PRIVATE barsim_cyclone barsim_fastdds CLI11::CLI11 OpenSSL::Crypto barsim_warnings)
# The loopback configurations of a program run from the build tree.
target_compile_definitions(barsim_runtime PRIVATE BARSIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
