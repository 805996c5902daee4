# HIL tests of the CANopen master against the emulated legs on vcan (label hil): run inside
# the vcan bench (hil/bench/run-in-bench.sh). Artifacts (candump -L logs, summaries) go to
# <build>/hil-artifacts/canopen/<test>/.
if(TARGET wavecue_can AND TARGET wavecue_drives)
  wavecue_hil_test(hil_canopen
    SOURCES canopen_hil_test.cpp
    DEPS wavecue::canopen wavecue::drives nlohmann_json::nlohmann_json
    TIMEOUT 600)
  target_compile_definitions(hil_canopen PRIVATE
    WAVECUE_HIL_ARTIFACTS="${CMAKE_BINARY_DIR}/hil-artifacts/canopen")
endif()
