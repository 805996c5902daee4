# Sea evaluation and cube clipping speed (Google Benchmark; not run by ctest).
add_executable(sea_bench sea_bench.cpp)
target_link_libraries(sea_bench PRIVATE wavecue::sea wavecue::hull benchmark::benchmark wavecue_warnings)
