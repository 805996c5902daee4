# HIL tests of the SocketCAN transport: run inside the vcan bench (label hil).
add_executable(wavecue_can_probe can_probe.cpp)
set_target_properties(wavecue_can_probe PROPERTIES OUTPUT_NAME wavecue-can-probe)
target_link_libraries(wavecue_can_probe PRIVATE wavecue_can wavecue_warnings)

wavecue_hil_test(hil_can_transport
  SOURCES transport_test.cpp interop_test.cpp tx_failure_test.cpp open_errors_test.cpp
  DEPS wavecue_can wavecue_alloc_counter
  TIMEOUT 600)
target_compile_definitions(hil_can_transport PRIVATE
  WAVECUE_CAN_PROBE="$<TARGET_FILE:wavecue_can_probe>")
add_dependencies(hil_can_transport wavecue_can_probe)
# The bench's own timeout (boot included) just under ctest's, so the bench reports and cleans up.
# Artifacts (the bench's candump -L log of every interface, bench.json, output.txt) in
# <build>/hil-artifacts/transport/.
set_tests_properties(hil_can_transport PROPERTIES ENVIRONMENT
  "WAVECUE_BENCH_TIMEOUT=570;WAVECUE_BENCH_ARTIFACTS=${CMAKE_BINARY_DIR}/hil-artifacts/transport")
