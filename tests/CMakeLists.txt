include(GoogleTest)

add_library(barsim_test_support INTERFACE)
target_include_directories(barsim_test_support INTERFACE ${PROJECT_SOURCE_DIR})

# One precompiled header for every unit test: the third-party headers they
# all parse (GoogleTest, Eigen, fmt, nlohmann/json), about half of a test's
# compile time.
add_executable(barsim_test_pch unit/pch_main.cpp)
target_link_libraries(barsim_test_pch PRIVATE barsim_core barsim_test_support GTest::gmock_main barsim_warnings)
target_precompile_headers(barsim_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Dense> <fmt/format.h>
                                                  <nlohmann/json.hpp> <string> <vector> <array> <cmath>)

# One GoogleTest executable per core file: tests/unit/<dir>/<name>.cpp.
function(barsim_add_unit_test name)
  add_executable(${name} ${name}.cpp ${ARGN})  # ARGN: more files of the same test
  target_link_libraries(${name} PRIVATE barsim_core barsim_test_support GTest::gmock_main barsim_warnings)
  target_precompile_headers(${name} REUSE_FROM barsim_test_pch)
  # Tests that check the docs against the code read them from the source tree.
  target_compile_definitions(${name} PRIVATE BARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS unit)
endfunction()

# The model's and the analysis' tests are pure numerics (fixed-size Eigen):
# the sanitizer subset leaves them to the release build (scripts/test.sh).
if(NOT (BARSIM_SANITIZE AND BARSIM_SANITIZER_SUBSET))
  add_subdirectory(unit/model)
  add_subdirectory(unit/analysis)
endif()
add_subdirectory(unit/control)
add_subdirectory(unit/sim)
add_subdirectory(unit/scenario)
add_subdirectory(unit/run)
add_subdirectory(unit/study)
add_subdirectory(unit/mcap)

add_subdirectory(unit/runtime)
add_subdirectory(unit/recorder)
add_subdirectory(unit/bridge)
add_subdirectory(unit/agent)
add_subdirectory(unit/plant)
add_subdirectory(unit/supervisor)
add_subdirectory(integration)
