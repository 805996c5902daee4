# wavecue — motion-platform controller for a speed-boat simulator.
# One library target per subsystem, one executable `wavecue` with subcommands.
cmake_minimum_required(VERSION 3.25)
project(wavecue VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(WAVECUE_WERROR "Treat warnings as errors (CI builds)" OFF)
option(WAVECUE_BENCHMARKS "Build Google Benchmark targets" ON)
option(WAVECUE_FUZZ "Build the libFuzzer target and its short ctest run (needs clang)" ON)

# Warnings for our own targets only (Simbody/Eigen headers are SYSTEM).
add_library(wavecue_warnings INTERFACE)
target_compile_options(wavecue_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Wunused -Woverloaded-virtual -Wconversion -Wno-sign-conversion
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(WAVECUE_WERROR)
  target_compile_options(wavecue_warnings INTERFACE -Werror)
endif()

# ---- Dependencies: all from Debian packages (scripts/setup.sh installs them) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
if(WAVECUE_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Helper: a subsystem library with public headers under include/wavecue/<name>/.
function(wavecue_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(wavecue_${name} STATIC ${ARG_SOURCES})
  target_include_directories(wavecue_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(wavecue_${name} PUBLIC ${ARG_DEPS} PRIVATE wavecue_warnings)
  add_library(wavecue::${name} ALIAS wavecue_${name})
endfunction()

enable_testing()
include(GoogleTest)

# Helper: a unit-test executable registered with ctest (label `unit` unless given).
function(wavecue_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main wavecue_warnings)
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

# Helper: a HIL test executable. It needs a kernel with vcan, so ctest runs it as ONE test
# through hil/bench/run-in-bench.sh, which gives it vcan0/vcan1 natively or inside
# user-mode-linux and returns its exit status and output. Label `hil`.
function(wavecue_hil_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main wavecue_warnings)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_test(NAME ${name}
    COMMAND ${PROJECT_SOURCE_DIR}/hil/bench/run-in-bench.sh $<TARGET_FILE:${name}> ${ARG_ARGS})
  # The bench's own watchdog fires 30 s before ctest's, so a hung test still leaves its output.
  math(EXPR bench_timeout "${ARG_TIMEOUT} - 30")
  set_tests_properties(${name} PROPERTIES LABELS hil TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "WAVECUE_BENCH_TIMEOUT=${bench_timeout}"
    RESOURCE_LOCK vcan_bench RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

add_subdirectory(tests/support)
add_subdirectory(src)      # subsystem libraries
add_subdirectory(rt)       # the real-time controller
add_subdirectory(hil)      # emulated legs, vcan bench, HIL tests (label `hil`)
add_subdirectory(src/app)  # the `wavecue` executable: links whatever libraries exist
add_subdirectory(tests)
