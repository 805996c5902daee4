# wavecue_rt: real-time building blocks (seqlock, SPSC ring, periodic threads, timing stats),
# the controller's non-RT services (console, recorder, helm input) and the controller itself.
file(GLOB WAVECUE_RT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(WAVECUE_RT_DEPS wavecue_core wavecue_config Threads::Threads nlohmann_json::nlohmann_json)
if(TARGET wavecue_shm)
  list(APPEND WAVECUE_RT_DEPS wavecue_shm)
endif()
wavecue_library(rt SOURCES ${WAVECUE_RT_SOURCES} DEPS ${WAVECUE_RT_DEPS})
