# Hardware-in-the-loop: the vcan bench (native or user-mode-linux), emulated legs, HIL tests.
foreach(sub bench transport drives canopen main)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
