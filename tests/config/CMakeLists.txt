wavecue_test(config_test SOURCES node_test.cpp DEPS wavecue::config)
