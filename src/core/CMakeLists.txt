wavecue_library(core SOURCES piecewise_linear.cpp)
