# Google Benchmark targets, one folder per subsystem (tests/bench/<subsystem>/). Built, never
# run by ctest: speed targets are measured with scripts/bench.sh and written down in docs/.
if(WAVECUE_BENCHMARKS)
  file(GLOB subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  foreach(d ${subdirs})
    if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
      add_subdirectory(${d})
    endif()
  endforeach()
endif()
