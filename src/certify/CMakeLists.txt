# Certification battery (whole chain: physics -> cueing -> kinematics -> safety).
wavecue_library(certify SOURCES certify.cpp
  DEPS wavecue::safety wavecue::cueing wavecue::kinematics wavecue::physics wavecue::config wavecue::core
       nlohmann_json::nlohmann_json)
