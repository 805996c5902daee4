# Safety layer tests: the limiter, config validation, states and watchdogs, the property test.
wavecue_test(safety_limiter_test SOURCES axis_limiter_test.cpp DEPS wavecue::safety)
wavecue_test(safety_layer_test SOURCES safety_layer_test.cpp safety_config_test.cpp
  DEPS wavecue::safety wavecue_alloc_counter)
wavecue_test(safety_property_test SOURCES safety_property_test.cpp DEPS wavecue::safety)
