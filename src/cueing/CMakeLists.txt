# Motion cueing: classical washout (Reid & Nahon), vestibular model, evaluation, synthetic
# manoeuvres. docs/cueing.md.
wavecue_library(cueing
  SOURCES filters.cpp config.cpp washout.cpp vestibular.cpp manoeuvres.cpp evaluate.cpp csv.cpp
  DEPS wavecue::config wavecue::core Eigen3::Eigen)
