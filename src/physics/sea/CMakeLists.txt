# wavecue_sea: the sea as an input of the boat model (include/wavecue/physics/sea.hpp).
wavecue_library(sea SOURCES sea.cpp spectrum.cpp sea_config.cpp
  DEPS wavecue::config Eigen3::Eigen)
