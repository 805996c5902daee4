wavecue_library(config SOURCES node.cpp DEPS wavecue::core yaml-cpp)
