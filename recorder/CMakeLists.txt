add_executable(barsim-recorder main.cpp recorder_node.cpp)
target_link_libraries(barsim-recorder PRIVATE barsim_runtime barsim_warnings)
