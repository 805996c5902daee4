# Physics: sea (wavecue_sea), hull of cubes (wavecue_hull), boat model (wavecue_physics).
foreach(sub sea hull model)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
