# Safety cycle benchmark (not run by ctest): target <= 2 us per cycle, zero allocations.
add_executable(bench_safety safety_bench.cpp)
target_link_libraries(bench_safety PRIVATE wavecue::safety wavecue_alloc_counter benchmark::benchmark
  benchmark::benchmark_main wavecue_warnings)
