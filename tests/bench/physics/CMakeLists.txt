if(NOT TARGET wavecue_physics)
  return()
endif()
add_executable(bench_physics_step bench_physics_step.cpp)
target_link_libraries(bench_physics_step PRIVATE wavecue::physics wavecue_alloc_counter
  benchmark::benchmark wavecue_warnings)
