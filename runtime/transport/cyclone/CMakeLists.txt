# The middleware interface (runtime/transport/middleware.hpp) on Cyclone DDS: the only
# library that names Cyclone or the generated C types.
add_library(barsim_cyclone
  convert.cpp
  entities.cpp
  host_config.cpp
  participant.cpp
  qos.cpp
)
target_include_directories(barsim_cyclone PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_cyclone PUBLIC barsim_core barsim_msg PRIVATE barsim_warnings)
# Cyclone's DDS Security plugins (Debian installs them outside the linker's
# path, in a directory of libddsc's own); runtime/transport/security.hpp.
find_library(BARSIM_DDS_SECURITY_AUTH NAMES dds_security_auth PATH_SUFFIXES libddsc0debian REQUIRED)
get_filename_component(barsim_security_plugin_dir "${BARSIM_DDS_SECURITY_AUTH}" DIRECTORY)
target_compile_definitions(barsim_cyclone PRIVATE BARSIM_DDS_SECURITY_PLUGIN_DIR="${barsim_security_plugin_dir}")
