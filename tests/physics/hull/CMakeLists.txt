wavecue_test(hull_test SOURCES hull_test.cpp DEPS wavecue::hull wavecue_alloc_counter)
target_compile_definitions(hull_test PRIVATE WAVECUE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../..")
wavecue_test(cube_clip_test SOURCES cube_clip_test.cpp DEPS wavecue::hull wavecue_alloc_counter)
