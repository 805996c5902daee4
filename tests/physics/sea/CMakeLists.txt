wavecue_test(sea_test SOURCES sea_test.cpp DEPS wavecue::sea wavecue_alloc_counter)
target_include_directories(sea_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../src/physics/sea)
target_compile_definitions(sea_test PRIVATE WAVECUE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../..")
wavecue_test(sea_lattice_test SOURCES sea_lattice_test.cpp DEPS wavecue::sea wavecue_alloc_counter)
