# Safety layer tests: the limiter, config validation, states and watchdogs, the property test.
wavecue_test(safety_limiter_test SOURCES axis_limiter_test.cpp DEPS wavecue::safety)
wavecue_test(safety_layer_test SOURCES safety_layer_test.cpp safety_config_test.cpp
  DEPS wavecue::safety wavecue_alloc_counter)
wavecue_test(safety_property_test SOURCES safety_property_test.cpp DEPS wavecue::safety)

# The certification battery end to end: `wavecue certify` over config/scenarios must exit 0
# (every limit held in every scenario), and the figures recomputed from its CSVs by
# scripts/plot_certify.py --check must agree with its summary.json.
# Debian's python3 has numpy/matplotlib (python3-numpy, python3-matplotlib); prefer it to any
# other python3 on PATH.
find_program(WAVECUE_SYS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(WAVECUE_SYS_PYTHON3 python3)
set(Python3_EXECUTABLE ${WAVECUE_SYS_PYTHON3})
if(TARGET wavecue AND WAVECUE_SYS_PYTHON3)
  add_test(NAME safety_certify_battery
    COMMAND sh -c "rm -rf ${CMAKE_CURRENT_BINARY_DIR}/certify && $<TARGET_FILE:wavecue> certify --scenarios ${PROJECT_SOURCE_DIR}/config/scenarios --report ${CMAKE_CURRENT_BINARY_DIR}/certify && ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/plot_certify.py --check ${CMAKE_CURRENT_BINARY_DIR}/certify"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(safety_certify_battery PROPERTIES LABELS unit TIMEOUT 600)
endif()
