# Added from src/platsim/CMakeLists.txt until `platsim` is in tests/CMakeLists.txt's list.
if(TARGET platsim_test OR NOT TARGET wavecue_platsim)
  return()
endif()
wavecue_test(platsim_test SOURCES platform_model_test.cpp config_test.cpp DEPS wavecue::platsim)
