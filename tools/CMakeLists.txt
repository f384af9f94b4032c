add_executable(barsim
  barsim/main.cpp
  barsim/analyze_command.cpp
  barsim/analysis_json.cpp
  barsim/sim_command.cpp
  barsim/text_table.cpp
)
target_link_libraries(barsim PRIVATE barsim_core CLI11::CLI11 barsim_warnings)
