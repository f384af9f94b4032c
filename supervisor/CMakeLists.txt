# The supervisor's logic (also what its unit tests link) and its program.
add_library(barsim_supervisor_logic STATIC supervisor_logic.cpp)
target_link_libraries(barsim_supervisor_logic PUBLIC barsim_runtime PRIVATE barsim_warnings)

add_executable(barsim-supervisor main.cpp supervisor_node.cpp)
target_link_libraries(barsim-supervisor PRIVATE barsim_supervisor_logic barsim_runtime barsim_warnings)
