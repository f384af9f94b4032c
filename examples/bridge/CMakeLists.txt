# A bridge of your own, built against an installed barsim:
#   cmake -S examples/bridge -B build-bridge -DCMAKE_PREFIX_PATH=/where/barsim/is/installed
#   cmake --build build-bridge
#   build-bridge/pd-bridge SCENARIO --vehicle 2 --domain D [--dds-config FILE]
# It uses nothing of barsim but its package (docs/bridge.md).
cmake_minimum_required(VERSION 3.25)
project(barsim_pd_bridge LANGUAGES CXX)

find_package(barsim CONFIG REQUIRED)

add_executable(pd-bridge main.cpp)
target_link_libraries(pd-bridge PRIVATE barsim::bridge)
target_compile_options(pd-bridge PRIVATE -Wall -Wextra -Wpedantic)
