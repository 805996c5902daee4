# Shared-memory publish (target <= 1 us) and read.
add_executable(shm_bench shm_bench.cpp)
target_link_libraries(shm_bench PRIVATE wavecue_shm benchmark::benchmark wavecue_warnings)
