add_executable(barsim-uav-agent main.cpp agent_node.cpp)
target_link_libraries(barsim-uav-agent PRIVATE barsim_runtime barsim_warnings)
