wavecue_test(canopen_test
  SOURCES protocol_test.cpp busload_test.cpp master_test.cpp leg_test.cpp
  DEPS wavecue::canopen wavecue::drives wavecue_alloc_counter)
