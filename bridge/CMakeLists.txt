# The bridge kit: one shared library with the agent side of the protocol,
# whose public header (include/barsim/bridge.hpp) names no DDS type. barsim's
# own libraries are linked into it and hidden, so a program built against it
# needs nothing but the header and the library (find_package(barsim CONFIG)).
# The kit's insides (also what its unit tests link).
add_library(barsim_kit STATIC agent_logic.cpp agent_node.cpp kit_types.cpp)
target_include_directories(barsim_kit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(barsim_kit PUBLIC barsim_runtime PRIVATE barsim_warnings)
set_target_properties(barsim_kit PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                            VISIBILITY_INLINES_HIDDEN ON)

# The kit's library exports Fast DDS's WriterProxy::get_thread_id() too (runtime/transport/fastdds/thread_id.cpp):
# an object of the library itself, which --exclude-libs below does not hide.
add_library(barsim_bridge SHARED run_agent.cpp $<TARGET_OBJECTS:barsim_fastdds_thread_id>)
add_library(barsim::bridge ALIAS barsim_bridge)
target_include_directories(barsim_bridge PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(barsim_bridge PRIVATE barsim_kit barsim_warnings)
target_compile_features(barsim_bridge PUBLIC cxx_std_20)
# Only run_agent() (and the thread id above) is exported; everything linked in stays inside.
target_link_options(barsim_bridge PRIVATE -Wl,--exclude-libs,ALL
                    $<$<NOT:$<BOOL:${BARSIM_SANITIZE}>>:-Wl,--no-undefined>)
set_target_properties(barsim_bridge PROPERTIES
  EXPORT_NAME bridge
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

install(TARGETS barsim_bridge EXPORT barsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/barsim/bridge.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/barsim)
install(EXPORT barsimTargets NAMESPACE barsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/barsim)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/barsimConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/barsimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/barsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/barsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/barsimConfig.cmake ${PROJECT_BINARY_DIR}/barsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/barsim)
