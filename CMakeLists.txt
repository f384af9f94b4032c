cmake_minimum_required(VERSION 3.25)
project(barsim VERSION 0.1.0 DESCRIPTION "Distributed simulator of a bar carried by two UAVs" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BARSIM_WERROR "Treat compiler warnings as errors" OFF)
option(BARSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BARSIM_BUILD_TESTS "Build the unit and integration tests" ON)
option(BARSIM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

# Project-wide warnings, applied through an interface target so that
# third-party code is not affected.
add_library(barsim_warnings INTERFACE)
target_compile_options(barsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion $<$<BOOL:${BARSIM_WERROR}>:-Werror>)
option(BARSIM_SANITIZER_SUBSET "With BARSIM_SANITIZE: build only the programs and the unit tests of runtime/, sim/, run/, scenario/ and control/ (CI's time budget)" OFF)
if(BARSIM_SANITIZE)
  # -O1: the unit tests' long integrations stay fast enough to run in CI; the
  # sanitizers keep their checks at this level. -g1 (line tables) is enough
  # for the reports' stack traces and halves the compile time of -g.
  # GCC 12's -Wmaybe-uninitialized gives false positives in libstdc++ under
  # the sanitizers' instrumentation.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -O1 -g1
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED)  # DDS Security (runtime/transport/security.cpp), campaign digests (core/study/sha256.cpp)

# Every program lands in build/<preset>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(idl)
add_subdirectory(runtime)
# Linked into the bridge kit's shared library too; no interposition, so
# calls within them stay as fast as in a position-dependent build.
foreach(library barsim_core barsim_msg barsim_cyclone barsim_fastdds_types barsim_fastdds barsim_runtime)
  set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()
add_subdirectory(bridge)
add_subdirectory(plant)
add_subdirectory(uav_agent)
add_subdirectory(supervisor)
add_subdirectory(recorder)
add_subdirectory(tools)

# cmake --install: the programs in bin/ (barsim run starts its children from
# there; tools/CMakeLists.txt installs the scripts beside them), the bridge
# kit (lib/, include/barsim/, lib/cmake/barsim/), the DDS configurations and
# shipped scenarios in share/barsim/. The container image
# (docker/Dockerfile) is built this way.
install(TARGETS barsim barsim-plant barsim-uav-agent barsim-supervisor barsim-recorder
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/barsim/config)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/barsim/scenarios)

if(BARSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(BARSIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
