# barsim's MCAP export (docs/tools.md): a writer of the MCAP format
# (mcap_writer.cpp, from its published specification: no MCAP library is
# packaged in Debian 12), the CDR of the ROS 2 messages, and a run
# directory's topics. zstd compresses the chunks (Debian: libzstd-dev),
# zlib's crc32 checks them (zlib1g-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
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
target_link_libraries(barsim_mcap PUBLIC barsim_core PRIVATE PkgConfig::ZSTD ZLIB::ZLIB barsim_warnings)
