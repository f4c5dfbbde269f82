pmbc_add_library(estimation
  batch_estimate.cpp
  ceres_fit_problem.cpp
  estimator_ceres.cpp
  estimator_covariance.cpp
  estimator_monte_carlo.cpp
  estimator_replay.cpp
  estimator_step.cpp
  estimator_study.cpp
  estimator_study_summary.cpp
  estimator_thesis.cpp
  fictitious_acid.cpp
  identifiability.cpp
)
# Ceres is public: residuals.hpp uses ceres::Jet, estimator_ceres.hpp uses Eigen.
target_link_libraries(pmbc_estimation PUBLIC pmbc_model Ceres::ceres Eigen3::Eigen)
