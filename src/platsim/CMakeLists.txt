# Multibody model of the Stewart platform (Simbody), for certification replays and tests.
# Until `platsim` is in the list of src/CMakeLists.txt this folder is added by src/certify.
if(TARGET wavecue_platsim)
  return()
endif()
# Simbody 3.7's headers do not compile as C++20: the Simbody part is its own C++17 library with a
# plain std-only interface (simbody_stewart.hpp); the public library is C++20 like the rest.
add_library(wavecue_platsim_simbody STATIC simbody_stewart.cpp)
set_target_properties(wavecue_platsim_simbody PROPERTIES CXX_STANDARD 17)
target_link_libraries(wavecue_platsim_simbody PUBLIC SimTKsimbody SimTKmath SimTKcommon PRIVATE wavecue_warnings)
wavecue_library(platsim SOURCES dynamics_config.cpp platform_model.cpp
  DEPS wavecue::kinematics wavecue::config wavecue::core Eigen3::Eigen)
target_link_libraries(wavecue_platsim PRIVATE wavecue_platsim_simbody)
target_compile_definitions(wavecue_platsim PRIVATE WAVECUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
