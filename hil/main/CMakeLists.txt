# The main job's own HIL checks (hil/main/run-main.sh is the README's main job, not a test).
# canlog_vs_candump: `wavecue canlog` (the main job's bus log) against can-utils' candump -L.
add_test(NAME canlog_vs_candump
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/canlog_vs_candump.sh $<TARGET_FILE:wavecue>)
set_tests_properties(canlog_vs_candump PROPERTIES LABELS hil TIMEOUT 270
  ENVIRONMENT "WAVECUE_BENCH_TIMEOUT=240"
  RESOURCE_LOCK vcan_bench RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
