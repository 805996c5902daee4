# Certification battery (whole chain available in main: cueing -> kinematics -> safety).
wavecue_library(certify SOURCES certify.cpp
  DEPS wavecue::safety wavecue::cueing wavecue::kinematics wavecue::config wavecue::core
       nlohmann_json::nlohmann_json)
