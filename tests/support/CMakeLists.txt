# Test support: allocation counting (replaces global operator new in the linking executable).
add_library(wavecue_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(wavecue_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
