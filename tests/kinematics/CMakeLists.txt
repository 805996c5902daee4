wavecue_test(kinematics_test SOURCES stewart_test.cpp platform_config_test.cpp
  DEPS wavecue::kinematics wavecue_alloc_counter)
