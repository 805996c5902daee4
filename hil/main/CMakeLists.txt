# The main job's own HIL checks (hil/main/run-main.sh is the README's main job, not a test).
# canlog_vs_candump: `wavecue canlog` (the main job's bus log) against can-utils' candump -L.
add_test(NAME canlog_vs_candump
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/canlog_vs_candump.sh $<TARGET_FILE:wavecue>)
set_tests_properties(canlog_vs_candump PROPERTIES LABELS hil TIMEOUT 270
  ENVIRONMENT "WAVECUE_BENCH_TIMEOUT=240"
  RESOURCE_LOCK vcan_bench RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# main_job: the README's main job, short (12 s of simulation; 10 ms cycles inside UML): the
# controller against the emulated legs over vcan, checked end to end (hil/main/main_job_test.sh).
add_test(NAME main_job
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/main_job_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(main_job PROPERTIES LABELS hil TIMEOUT 600
  RESOURCE_LOCK vcan_bench RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
