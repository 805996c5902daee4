# The platform's multibody model (src/platsim).
wavecue_test(platsim_test SOURCES platform_model_test.cpp config_test.cpp DEPS wavecue::platsim)
# The battery's force check end to end (certify links platsim).
if(TARGET wavecue_certify)
  wavecue_test(platsim_certify_test SOURCES certify_forces_test.cpp DEPS wavecue::certify nlohmann_json::nlohmann_json)
  target_compile_definitions(platsim_certify_test PRIVATE WAVECUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
