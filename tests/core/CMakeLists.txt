wavecue_test(core_test SOURCES piecewise_linear_test.cpp
  DEPS wavecue::core wavecue_alloc_counter)
