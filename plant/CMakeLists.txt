# The plant's protocol without middleware (unit-tested in tests/unit/plant)
# and its wiring on a node.
add_library(barsim_plant_logic STATIC plant_logic.cpp plant_stepping.cpp plant_stage.cpp recorder_watch.cpp)
target_include_directories(barsim_plant_logic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_plant_logic PUBLIC barsim_runtime PRIVATE barsim_warnings)

add_executable(barsim-plant main.cpp plant_node.cpp node_transport.cpp)
target_link_libraries(barsim-plant PRIVATE barsim_plant_logic barsim_runtime barsim_warnings)
