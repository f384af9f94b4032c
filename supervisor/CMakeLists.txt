add_executable(barsim-supervisor main.cpp supervisor_node.cpp)
target_link_libraries(barsim-supervisor PRIVATE barsim_runtime barsim_warnings)
