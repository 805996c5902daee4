# CANopen (CiA 301 / CiA 402) master subset and the bus-load calculator. Pure codecs and
# state machines are pure (no socket); bus.cpp is the SocketCAN glue (MasterBus).
set(_canopen_deps wavecue::config wavecue::core)
if(TARGET wavecue_can)
  list(APPEND _canopen_deps wavecue::can)
endif()
set(_canopen_src protocol.cpp layout.cpp master.cpp)
if(TARGET wavecue_can)
  list(APPEND _canopen_src bus.cpp)  # the SocketCAN glue
endif()
wavecue_library(canopen SOURCES ${_canopen_src} DEPS ${_canopen_deps})
