# Emulated CiA 402 legs (library wavecue_drives): the pure leg model (leg.cpp) and, when the
# SocketCAN transport exists, the process loop behind `wavecue drives` (bench.cpp).
set(_drives_src leg.cpp)
if(TARGET wavecue_can)
  list(APPEND _drives_src bench.cpp)
endif()
add_library(wavecue_drives STATIC ${_drives_src})
target_include_directories(wavecue_drives PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavecue_drives PUBLIC wavecue::canopen wavecue::config
  PRIVATE nlohmann_json::nlohmann_json wavecue_warnings)
if(TARGET wavecue_can)
  target_link_libraries(wavecue_drives PUBLIC wavecue::can)
endif()
add_library(wavecue::drives ALIAS wavecue_drives)
