add_subdirectory(mcap)

add_executable(barsim
  barsim/main.cpp
  barsim/command_runner.cpp
  barsim/plot_command.cpp
  barsim/analyze_command.cpp
  barsim/analysis_json.cpp
  barsim/campaign_command.cpp
  barsim/campaign_directory.cpp
  barsim/campaign_pool.cpp
  barsim/campaign_sample_commands.cpp
  barsim/export_command.cpp
  barsim/child_process.cpp
  barsim/hosts_config_command.cpp
  barsim/map_command.cpp
  barsim/new_command.cpp
  barsim/progress_line.cpp
  barsim/run_children.cpp
  barsim/run_command.cpp
  barsim/run_monitor.cpp
  barsim/security_command.cpp
  barsim/scene_commands.cpp
  barsim/sim_command.cpp
  barsim/stability_gate.cpp
  barsim/text_table.cpp
)
target_link_libraries(barsim PRIVATE barsim_runtime barsim_mcap barsim_warnings)
# barsim new copies these when run from the build tree (installed: share/barsim/scenarios).
target_compile_definitions(barsim PRIVATE BARSIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# barsim run starts these from its own directory.
add_dependencies(barsim barsim-plant barsim-uav-agent barsim-supervisor barsim-recorder)

# barsim plot, animate, watch, map and campaign run the scripts of tools/plot, installed
# next to the programs (the modules they share beside them).
set(barsim_scripts barsim-plot:barsim_plot.py barsim-map-plot:barsim_map.py barsim-animate:barsim_animate.py
    barsim-watch:barsim_watch.py barsim-campaign-plot:barsim_campaign.py barsim_rundir.py:barsim_rundir.py
    barsim_scene.py:barsim_scene.py barsim_sag.py:barsim_sag.py barsim_cables.py:barsim_cables.py)
# barsim campaign --dask runs the Dask driver of tools/campaign, installed the same way.
list(APPEND barsim_scripts barsim-campaign-dask:campaign/barsim_campaign_dask.py)
set(barsim_script_outputs)
foreach(pair IN LISTS barsim_scripts)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 installed)
  list(GET pair 1 source)
  if(NOT source MATCHES "/")
    set(source plot/${source})
  endif()
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/bin/${installed}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${source}
                             ${PROJECT_BINARY_DIR}/bin/${installed}
                     DEPENDS ${source})
  list(APPEND barsim_script_outputs ${PROJECT_BINARY_DIR}/bin/${installed})
endforeach()
add_custom_target(barsim_plot_script ALL DEPENDS ${barsim_script_outputs})
install(PROGRAMS ${barsim_script_outputs} DESTINATION ${CMAKE_INSTALL_BINDIR})
add_dependencies(barsim barsim_plot_script)
