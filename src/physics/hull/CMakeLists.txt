# wavecue_hull: the hull of cubes and the cube/water-plane clipping
# (include/wavecue/physics/hull.hpp, cube_clip.hpp).
wavecue_library(hull SOURCES hull.cpp rib.cpp mesh.cpp hull_config.cpp cube_clip.cpp
  DEPS wavecue::config Eigen3::Eigen)
