add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE barsim_core benchmark::benchmark barsim_warnings)
target_compile_definitions(bench_core PRIVATE BARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
