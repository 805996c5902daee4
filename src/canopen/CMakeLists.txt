# CANopen (CiA 301 / CiA 402) master subset and the bus-load calculator. Pure codecs and
# state machines: no socket here (the SocketCAN glue lives with the callers).
set(_canopen_deps wavecue::config wavecue::core)
if(TARGET wavecue_can)
  list(APPEND _canopen_deps wavecue::can)
endif()
wavecue_library(canopen SOURCES protocol.cpp layout.cpp master.cpp DEPS ${_canopen_deps})
