# Sea evaluation and cube clipping speed (Google Benchmark; not run by ctest).
add_executable(sea_bench sea_bench.cpp)
target_link_libraries(sea_bench PRIVATE wavecue::sea wavecue::hull benchmark::benchmark wavecue_warnings)
# Data for the pictures in docs/sea_hull.md (scripts/plot_sea_hull.py runs it).
add_executable(sea_hull_dump sea_hull_dump.cpp)
target_link_libraries(sea_hull_dump PRIVATE wavecue::sea wavecue::hull wavecue_warnings)
