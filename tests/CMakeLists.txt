include(GoogleTest)

add_library(barsim_test_support INTERFACE)
target_include_directories(barsim_test_support INTERFACE ${PROJECT_SOURCE_DIR})

# One GoogleTest executable per core file: tests/unit/<dir>/<name>.cpp.
function(barsim_add_unit_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE barsim_core barsim_test_support GTest::gmock_main barsim_warnings)
  # Tests that check the docs against the code read them from the source tree.
  target_compile_definitions(${name} PRIVATE BARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS unit)
endfunction()

add_subdirectory(unit/model)
add_subdirectory(unit/control)
add_subdirectory(unit/analysis)
add_subdirectory(unit/sim)
add_subdirectory(unit/scenario)
add_subdirectory(unit/run)

add_subdirectory(unit/runtime)
add_subdirectory(integration)
