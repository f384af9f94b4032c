# The recorder's logic apart from its wiring: tests/unit/recorder drives it with a fake transport.
add_library(barsim_recorder_logic STATIC recorder_logic.cpp)
target_link_libraries(barsim_recorder_logic PUBLIC barsim_runtime PRIVATE barsim_warnings)

add_executable(barsim-recorder main.cpp recorder_node.cpp)
target_link_libraries(barsim-recorder PRIVATE barsim_recorder_logic barsim_runtime barsim_warnings)
