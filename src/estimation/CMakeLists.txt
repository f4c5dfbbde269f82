add_library(pmbc_estimation
  estimator_ceres.cpp
  estimator_study.cpp
  estimator_thesis.cpp
  fictitious_acid.cpp
  identifiability.cpp
)
target_include_directories(pmbc_estimation PUBLIC ${PROJECT_SOURCE_DIR}/src)
# Ceres is public: residuals.hpp uses ceres::Jet, estimator_ceres.hpp uses Eigen.
target_link_libraries(pmbc_estimation PUBLIC pmbc_model Ceres::ceres Eigen3::Eigen)
