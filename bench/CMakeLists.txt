add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE barsim_core benchmark::benchmark barsim_warnings)
target_compile_definitions(bench_core PRIVATE BARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The machine's floor for a realtime run: the step's exchange without DDS (bench/realtime_benchmark.py).
add_executable(bench_realtime_floor realtime_floor.cpp)
target_link_libraries(bench_realtime_floor PRIVATE barsim_runtime CLI11::CLI11 fmt::fmt barsim_warnings)
