add_executable(barsim
  barsim/main.cpp
  barsim/plot_command.cpp
  barsim/analyze_command.cpp
  barsim/analysis_json.cpp
  barsim/child_process.cpp
  barsim/hosts_config_command.cpp
  barsim/map_command.cpp
  barsim/progress_line.cpp
  barsim/run_command.cpp
  barsim/security_command.cpp
  barsim/sim_command.cpp
  barsim/stability_gate.cpp
  barsim/text_table.cpp
)
target_link_libraries(barsim PRIVATE barsim_runtime barsim_warnings)
# barsim run starts these from its own directory.
add_dependencies(barsim barsim-plant barsim-uav-agent barsim-supervisor barsim-recorder)

# barsim plot runs tools/plot/barsim_plot.py, installed next to the programs.
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/bin/barsim-plot
                   COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/plot/barsim_plot.py
                           ${PROJECT_BINARY_DIR}/bin/barsim-plot
                   DEPENDS plot/barsim_plot.py)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/bin/barsim-map-plot
                   COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/plot/barsim_map.py
                           ${PROJECT_BINARY_DIR}/bin/barsim-map-plot
                   DEPENDS plot/barsim_map.py)
add_custom_target(barsim_plot_script ALL DEPENDS ${PROJECT_BINARY_DIR}/bin/barsim-plot
                                                 ${PROJECT_BINARY_DIR}/bin/barsim-map-plot)
add_dependencies(barsim barsim_plot_script)
