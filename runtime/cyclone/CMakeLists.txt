# The middleware interface (runtime/middleware.hpp) on Cyclone DDS: the only
# library that names Cyclone or the generated C types.
add_library(barsim_cyclone
  convert.cpp
  entities.cpp
  participant.cpp
  qos.cpp
  wire.cpp
)
target_include_directories(barsim_cyclone PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_cyclone PUBLIC barsim_core barsim_msg PRIVATE barsim_warnings)
