wavecue_test(rt_test
  SOURCES seqlock_test.cpp spsc_ring_test.cpp cycle_test.cpp timing_test.cpp thread_test.cpp
  DEPS wavecue_rt wavecue_alloc_counter)
