# Certification battery (whole chain: physics -> cueing -> kinematics -> safety), with actuator
# force checks replayed through the platform's multibody model (src/platsim).
wavecue_library(certify SOURCES certify.cpp
  DEPS wavecue::safety wavecue::cueing wavecue::kinematics wavecue::physics wavecue::platsim wavecue::config wavecue::core
       nlohmann_json::nlohmann_json)
