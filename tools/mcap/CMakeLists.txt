# barsim's MCAP export (docs/tools.md): a writer of the MCAP format
# (mcap_writer.cpp, from its published specification: no MCAP library is
# packaged in Debian 12), the CDR of the ROS 2 messages, and a run
# directory's topics. zstd compresses the chunks when the build has it
# (Debian: libzstd-dev; without it they are uncompressed), zlib's crc32
# checks them (zlib1g-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

add_library(barsim_mcap STATIC
  mcap_writer.cpp
  ros_messages.cpp
  trajectory_table.cpp
  cable_curve.cpp
  run_scene.cpp
  run_export.cpp
)
target_include_directories(barsim_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_mcap PUBLIC barsim_core PRIVATE ZLIB::ZLIB barsim_warnings)
if(ZSTD_FOUND)
  target_link_libraries(barsim_mcap PRIVATE PkgConfig::ZSTD)
  target_compile_definitions(barsim_mcap PRIVATE BARSIM_MCAP_ZSTD=1)
else()
  target_compile_definitions(barsim_mcap PRIVATE BARSIM_MCAP_ZSTD=0)
  message(STATUS "libzstd not found: barsim export --mcap writes uncompressed chunks (Debian: libzstd-dev)")
endif()
