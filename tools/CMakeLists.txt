add_executable(barsim
  barsim/main.cpp
  barsim/analyze_command.cpp
  barsim/analysis_json.cpp
  barsim/child_process.cpp
  barsim/progress_line.cpp
  barsim/run_command.cpp
  barsim/sim_command.cpp
  barsim/stability_gate.cpp
  barsim/text_table.cpp
)
target_link_libraries(barsim PRIVATE barsim_runtime CLI11::CLI11 barsim_warnings)
# barsim run starts these from its own directory.
add_dependencies(barsim barsim-plant barsim-uav-agent barsim-supervisor barsim-recorder)
