# Cueing benchmarks: one classical-washout step (target: washout + IK within 2 us per cycle).
add_executable(cueing_bench cueing_bench.cpp)
target_link_libraries(cueing_bench PRIVATE wavecue::cueing wavecue_alloc_counter
  benchmark::benchmark wavecue_warnings)
