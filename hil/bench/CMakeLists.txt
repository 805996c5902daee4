# The vcan bench: run-in-bench.sh (no build step) and a tool that measures system-call and
# CAN batch costs inside it (docs/hil_bench.md). Not a test.
add_executable(wavecue_bench_syscalls syscall_cost.cpp)
set_target_properties(wavecue_bench_syscalls PROPERTIES OUTPUT_NAME wavecue-bench-syscalls)
target_link_libraries(wavecue_bench_syscalls PRIVATE wavecue_can wavecue_warnings)

# The bench script itself: status/arguments/output, interfaces, native mode (nested in UML),
# bad usage, a kernel ending without status, a hung command, nothing left behind.
add_test(NAME hil_bench_selftest COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/selftest.sh)
# Artifacts in <build>/hil-artifacts/bench/: selftest.txt, and for the case with CAN traffic
# the bench's candump -L log, bench.json and output.txt (script/).
set_tests_properties(hil_bench_selftest PROPERTIES ENVIRONMENT
  "WAVECUE_BENCH_TIMEOUT=500;WAVECUE_HIL_ARTIFACTS=${CMAKE_BINARY_DIR}/hil-artifacts/bench")
set_tests_properties(hil_bench_selftest PROPERTIES LABELS hil TIMEOUT 600
  RESOURCE_LOCK vcan_bench RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
