# Emulated CiA 402 legs (library wavecue_drives). Pure leg model + the vcan process loop.
add_library(wavecue_drives STATIC leg.cpp)
target_include_directories(wavecue_drives PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavecue_drives PUBLIC wavecue::canopen PRIVATE wavecue_warnings)
add_library(wavecue::drives ALIAS wavecue_drives)
