# barsim's reference agent: its law on the bridge kit, like any bridge.
add_executable(barsim-uav-agent main.cpp reference_law.cpp)
target_link_libraries(barsim-uav-agent PRIVATE barsim::bridge barsim_core barsim_warnings)
set_target_properties(barsim-uav-agent PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
