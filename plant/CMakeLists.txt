add_executable(barsim-plant main.cpp plant_node.cpp)
target_link_libraries(barsim-plant PRIVATE barsim_runtime barsim_warnings)
