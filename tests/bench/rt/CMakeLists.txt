# Real-time building blocks and the controller's per-cycle functions (docs/realtime.md).
add_executable(rt_bench rt_bench.cpp)
target_link_libraries(rt_bench PRIVATE wavecue_rt benchmark::benchmark wavecue_warnings)
get_property(_rt_chain GLOBAL PROPERTY WAVECUE_RT_HAVE_CHAIN)
if(_rt_chain AND TARGET wavecue_drives)
  add_executable(rt_cycle_bench rt_cycle_bench.cpp)
  target_include_directories(rt_cycle_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/rt)
  target_link_libraries(rt_cycle_bench PRIVATE wavecue_rt wavecue_drives benchmark::benchmark wavecue_warnings)
endif()
