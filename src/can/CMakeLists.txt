# SocketCAN transport (CAN_RAW): docs/can_transport.md.
wavecue_library(can SOURCES socket.cpp frame.cpp DEPS wavecue_core)
