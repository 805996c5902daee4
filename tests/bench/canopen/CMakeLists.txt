# Google Benchmark: the master's cycle (SYNC + 6 RPDOs built, 6 TPDOs decoded).
add_executable(bench_canopen master_bench.cpp)
target_include_directories(bench_canopen PRIVATE ${PROJECT_SOURCE_DIR}/tests/canopen)
target_link_libraries(bench_canopen PRIVATE wavecue::canopen wavecue::drives benchmark::benchmark
  wavecue_warnings)
target_compile_definitions(bench_canopen PRIVATE WAVECUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
