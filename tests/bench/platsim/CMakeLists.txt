# Platform multibody model (Simbody): cost of one 1 ms step of the certification replay.
if(NOT TARGET wavecue_platsim)
  return()
endif()
add_executable(platsim_bench platsim_bench.cpp)
target_link_libraries(platsim_bench PRIVATE wavecue::platsim wavecue_alloc_counter
  benchmark::benchmark wavecue_warnings)
