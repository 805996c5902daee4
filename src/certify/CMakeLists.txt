# Certification battery (whole chain: physics -> cueing -> kinematics -> safety), with actuator
# force checks replayed through the platform's multibody model (src/platsim).
# src/platsim is not in src/CMakeLists.txt's folder list yet: add it here (it guards itself).
if(NOT TARGET wavecue_platsim AND EXISTS ${PROJECT_SOURCE_DIR}/src/platsim/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/src/platsim ${CMAKE_BINARY_DIR}/src/platsim)
endif()
wavecue_library(certify SOURCES certify.cpp
  DEPS wavecue::safety wavecue::cueing wavecue::kinematics wavecue::physics wavecue::platsim wavecue::config wavecue::core
       nlohmann_json::nlohmann_json)
# tests/platsim (model + the battery's force check) is not in tests/CMakeLists.txt's list yet:
# added here, once both libraries exist (its CMakeLists guards against a second add).
if(NOT TARGET platsim_test AND EXISTS ${PROJECT_SOURCE_DIR}/tests/platsim/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/platsim ${CMAKE_BINARY_DIR}/tests/platsim_from_src)
endif()
