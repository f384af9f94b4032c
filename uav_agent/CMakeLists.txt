# barsim's reference agent: its law on the bridge kit, like any bridge. The
# law is a library of its own: the test tools fly it too.
add_library(barsim_reference_law STATIC reference_law.cpp)
target_link_libraries(barsim_reference_law PUBLIC barsim::bridge barsim_core PRIVATE barsim_warnings)

add_executable(barsim-uav-agent main.cpp)
target_link_libraries(barsim-uav-agent PRIVATE barsim_reference_law barsim_warnings)
set_target_properties(barsim-uav-agent PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
