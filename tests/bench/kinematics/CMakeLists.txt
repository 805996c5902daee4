# Kinematics benchmarks: IK, leg rates, FK (from the previous pose and from home), check.
add_executable(kinematics_bench kinematics_bench.cpp)
target_link_libraries(kinematics_bench PRIVATE wavecue::kinematics wavecue_alloc_counter
  benchmark::benchmark wavecue_warnings)
